#pragma once
// Groups of small neighbouring triangles that share one patch. On a finely tessellated mesh
// (triangles far smaller than the patch size s) one patch per triangle makes the patch count
// follow the triangles, not the area; grouping makes a group no bigger than an ordinary patch:
//   - members are edge-connected through welded vertices and belong to one object;
//   - every member's normal is within kGroupNormalDeg of the seed's (no group crosses a crease);
//   - the members' total area is <= s^2 and every member corner lies within s of the seed's
//     centroid (diameter <= 2 s: as an ordinary piece, e.g. a right isosceles piece of area
//     s^2, whose hypotenuse is 2 s). On a plane the area stops a group first (a disc of
//     radius s has area pi s^2), so groups are compact, of area near s^2.
// Seeds are taken in triangle-index order and grown breadth first, neighbours in ascending
// index order, so the groups depend only on the mesh and s (not on threads).
#include <cstdint>
#include <span>
#include <vector>

#include "core/geometry/mesh.hpp"

namespace sightline {

inline constexpr double kGroupNormalDeg = 10.0;

struct TriangleGroups {
  // Group g holds triangles[first[g] .. first[g + 1]), its seed first, then in growth order.
  // Only groups of two or more triangles are listed.
  std::vector<std::uint32_t> first{0};
  std::vector<std::uint32_t> triangles;
  std::size_t count() const { return first.size() - 1; }
  std::span<const std::uint32_t> members(std::size_t g) const {
    return {triangles.data() + first[g], first[g + 1] - first[g]};
  }
};

// Groups the triangles with eligible[t] != 0 (the caller passes those left whole by patching);
// other triangles are never members. Precondition: eligible.size() == mesh.triangle_count(),
// size > 0.
TriangleGroups group_small_triangles(const Mesh& mesh, std::span<const std::uint8_t> eligible,
                                     double size);

}  // namespace sightline
