#pragma once
// Fast generalized winding number (Jacobson et al. 2013; tree evaluation after Barill et al.
// 2018): the signed solid angle a set of triangles subtends at a point, over 4 pi. About 1
// inside a closed outward-facing solid, 0 outside, an integer off the surface of any closed,
// consistently oriented surface, and a graceful "insideness" for open, nested or
// interpenetrating meshes (a body whose skin has gaps still reads close to 1 inside).
//
// Clusters of triangles far from the query point (distance > accuracy x their radius) count
// through their dipole term (area-weighted normal); nearer ones exactly (Van Oosterom &
// Strackee). The far-field error is a small fraction of what those clusters subtend, so
// decisions against 0.5 are reliable away from the surface. Queries are const and lock-free.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/geometry/mesh.hpp"

namespace sightline {

class WindingNumber {
 public:
  // Over the triangles t of `mesh` with include[t] != 0 (every triangle when include is empty).
  // Triangles with an edge longer than `max_edge` (metres; 0 = none) are halved at their longest
  // edge until they fit (the solid angle adds up exactly): a large triangle near the query point
  // would otherwise keep its whole cluster out of the far field. At most `max_pieces` pieces
  // (or the triangle count): the edge bound is doubled until they fit.
  explicit WindingNumber(const Mesh& mesh, std::span<const std::uint8_t> include = {},
                         double max_edge = 0.0, std::size_t max_pieces = std::size_t{1} << 18,
                         double accuracy = 2.0);

  double at(const Vec3& p) const;
  bool empty() const { return tris_.empty(); }
  double area() const { return area_; }  // m^2 of the included triangles
  const Aabb& box() const { return box_; }  // of the included triangles

 private:
  struct Node {
    Vec3 centre = Vec3::Zero();       // area-weighted centroid
    Vec3 normal_area = Vec3::Zero();  // sum of area x unit normal (half the edge cross products)
    double radius = 0.0;   // every vertex of the cluster lies within it of the centre
    std::uint32_t first = 0, count = 0;  // leaf: tris_[first, first + count)
    std::uint32_t left = 0;              // inner node: children left and left + 1
  };
  void build(std::uint32_t id, std::uint32_t first, std::uint32_t count);

  std::vector<std::array<Vec3, 3>> tris_;
  std::vector<Node> nodes_;
  double accuracy_;
  double area_ = 0.0;
  Aabb box_;
};

// Solid angle (steradians, signed: positive when p sees the triangle's back, i.e. from inside)
// of triangle (a, b, c) at p.
double triangle_solid_angle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace sightline
