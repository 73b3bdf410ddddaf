#pragma once
// Flood fill of the free voxels of a grid.
#include <vector>

#include "core/deadline.hpp"
#include "core/free_space/voxel_grid.hpp"

namespace sightline {

// 6-connected flood fill of the voxels not in `blocked`, from `seeds` (seeds that are blocked
// are ignored). Returns the filled voxels (same layout as `blocked`). Scanline fill on x-runs,
// word-wide; memory: the output grid plus a stack of run seeds. With a deadline, stops early
// once it has passed (checked every few thousand runs): then deadline->hit() and the fill is
// incomplete (not to be used).
VoxelGrid flood_fill(const VoxelGrid& blocked, const std::vector<VoxelIndex>& seeds,
                     DeadlineLatch* deadline = nullptr);


}  // namespace sightline
