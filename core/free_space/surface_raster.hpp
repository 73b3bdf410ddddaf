#pragma once
// Conservative rasterisation of a triangle soup into a voxel grid, dilated by a clearance.
#include "core/deadline.hpp"
#include "core/free_space/voxel_grid.hpp"
#include "core/geometry/mesh.hpp"

namespace sightline {

// Marks every voxel whose box, grown by `clearance` on each side, meets a triangle of the mesh
// (exact triangle-box overlap), i.e. every voxel with a point closer than `clearance` to the
// surface in the max-norm. A point in an unmarked voxel is therefore at Euclidean distance
// >= clearance from every triangle. Works on any triangle soup: no closedness, orientation or
// disjointness is assumed. Parallel over triangles.
// With a deadline, stops early once it has passed (checked every few triangles, and every voxel
// layer of a large one): then deadline->hit() and `blocked` is incomplete (not to be used).
void rasterise_surface(const Mesh& mesh, double clearance, VoxelGrid& blocked,
                       DeadlineLatch* deadline = nullptr);

}  // namespace sightline
