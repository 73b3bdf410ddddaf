#pragma once
// The gradient of the generalized winding number (winding_number.hpp), from the surface's net
// boundary alone.
//
// Off a triangle, the solid angle it subtends changes as the Biot-Savart field of its three
// oriented edges, and an edge that two triangles use in opposite directions cancels. So at any
// point off the surface the gradient is a sum over the edges that do not cancel: holes, rims,
// seams between unwelded or inconsistently wound triangles. For a skin that is closed but for a
// few such edges, this is far cheaper than the winding number itself, and it varies slowly
// away from those edges: the winding number can be carried from one reading to nearby points
// along segments that cross no surface.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/geometry/mesh.hpp"

namespace sightline {

class WindingGradient {
 public:
  // Over the triangles t of `mesh` with include[t] != 0 (every triangle when include is
  // empty), as WindingNumber counts them. Edges are matched by vertex index (build_mesh welds
  // equal positions).
  explicit WindingGradient(const Mesh& mesh, std::span<const std::uint8_t> include = {});

  // The edges left after cancellation (each with its net multiplicity).
  std::size_t edge_count() const { return edges_.size(); }

  // d(winding number)/dp at p, per metre. `nearest2`, when given, receives the squared
  // distance from p to the nearest edge left (infinity when there is none). Precondition: p is
  // off the surface (on it the winding number jumps).
  Vec3 at(const Vec3& p, double* nearest2 = nullptr) const;

 private:
  struct Edge {
    Vec3 a, b;
    double weight;  // uses a -> b minus uses b -> a
  };
  std::vector<Edge> edges_;
};

}  // namespace sightline
