#pragma once
// Space the surface encloses, by generalized winding number: the rule that keeps a robot coming
// from outside out of a body whose skin has gaps (scans, CAD exports), even gaps wider than it.
//
// A robot that starts outside (no start, or a start where |winding| <= 0.5) must not enter
// space where |winding| > 0.5: the inside of a body as the surface's orientation sees it,
// whether or not the surface is closed. A start where |winding| > 0.5 (inside a room, a tank, a
// duct) asks for that interior: the rule is off and only the clearance seals openings.
// |winding| is used, so bodies wound inwards count too.
#include <cstddef>
#include <optional>

#include "core/free_space/sparse_grid.hpp"
#include "core/geometry/mesh.hpp"
#include "core/stop_condition.hpp"

namespace sightline {

// Blocks every reached unit of `grid` whose winding number reads |winding| > 0.5 (see above)
// and returns how many voxels it blocked (the reach is then stale: flood again). The winding
// is read at the centre of homogeneous units and, per connected part of a leaf's reached voxels
// (6-connected inside the leaf: no surface passes between two adjacent free centres, both at
// least the free distance from it), at the part's first and last voxel; voxel by voxel when
// the two disagree or either is near 0.5 (there, when the open part's net boundary has few
// edges, a reading is carried from its neighbour along the winding number's gradient, see
// core/geometry/winding_gradient.hpp, and read afresh near a boundary edge or near 0.5). `grid` is
// flooded from the start (when given) or from the grid boundary. Closed objects are integer-valued
// and constant on each flooded region, so only the open objects' triangles are evaluated per point:
// closed ones count once, at the start (or as 0 when the grid box holds the whole mesh, so the
// boundary lies outside every closed object). Returns 0 at once when the start is inside or no
// object is open. Parallel over points. With a deadline, stops early once it has passed: then
// deadline->hit() and the grid is not to be used.
std::size_t block_enclosed(const Mesh& mesh, const std::optional<Vec3>& start, SparseFreeGrid& grid,
                           StopLatch* deadline = nullptr);

}  // namespace sightline
