#include "core/free_space/reachable_space.hpp"

#include <chrono>
#include <cstdio>

#include "core/error.hpp"
#include "core/free_space/enclosed_space.hpp"
#include "core/geometry/ray_box.hpp"
#include "core/metres_text.hpp"

namespace sightline {
namespace {

}  // namespace

void ReachableOptions::validate() const {
  if (!std::isfinite(voxel_size) || voxel_size < 0.0) {
    throw ParameterError("voxel_size", "must be a finite number of metres >= 0 (0 = automatic)");
  }
  if (memory_budget < 1) throw ParameterError("free_space_memory", "must be at least 1 byte");
  if (start && !start->allFinite()) throw ParameterError("start", "must be finite");
}

ReachableSpace::ReachableSpace(const Mesh& mesh, const Aabb& workspace, double clearance,
                               const ReachableOptions& options)
    : workspace_(workspace), clearance_(clearance) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  if (workspace.empty() || !workspace.min.allFinite() || !workspace.max.allFinite() ||
      !(workspace.extent().minCoeff() > 0.0)) {
    throw ParameterError("workspace", "the box is empty or not finite");
  }
  Aabb grid_box = workspace;
  if (options.region) {
    for (int i = 0; i < 3; ++i) {
      grid_box.min[i] = std::max(grid_box.min[i], options.region->min[i]);
      grid_box.max[i] = std::min(grid_box.max[i], options.region->max[i]);
    }
    if (options.start) grid_box.add(*options.start);
    if (!(grid_box.extent().minCoeff() > 0.0)) grid_box = workspace;
    grid_box.min = grid_box.min.cwiseMax(workspace.min);
    grid_box.max = grid_box.max.cwiseMin(workspace.max);
  }
  double h = options.voxel_size > 0.0 ? options.voxel_size
             : clearance > 0.0        ? clearance / ReachableOptions::kVoxelsPerClearance
                                      : options.fallback_voxel_size;
  if (!(h > 0.0) || !std::isfinite(h)) h = workspace.extent().maxCoeff() / 64.0;
  stats_.requested_voxel_size = h;
  // Largest cell side (cells are extent / ceil(extent / h)) and the dip it allows between
  // adjacent centres (see the header).
  double cell = 0.0;
  for (int i = 0; i < 3; ++i)
    cell = std::max(cell, grid_box.extent()[i] /
                              std::max(1.0, std::ceil(grid_box.extent()[i] / h * (1.0 - 1e-12))));
  const double dip = std::sqrt(clearance * clearance + 0.25 * cell * cell) - clearance;
  const double free_distance = clearance + dip * (1.0 + 1e-9);
  if (options.start && !workspace.contains(*options.start)) {
    throw ParameterError("start", "the start lies outside the workspace");
  }
  StopLatch deadline(options.stop);
  grid_ = SparseFreeGrid(mesh, grid_box, h, free_distance, options.memory_budget,
                         "free_space_memory", &deadline);
  VoxelIndex s{0, 0, 0};
  if (options.start && !grid_.locate(*options.start, s)) {
    throw ParameterError("start", "the start lies outside the workspace");
  }
  if (deadline.hit()) {
    // Nothing below runs: the grid is incomplete.
  } else if (options.start) {
    if (!grid_.voxel_free(s)) {
      throw ParameterError("start",
                           "the start is in blocked space: its voxel centre is within "
                           "{clearance} (" +
                               metres_text(clearance) + ") plus " + metres_text(dip) +
                               " of a surface at a voxel size of " +
                               metres_text(grid_.cell().maxCoeff()));
    }
    start_ = *options.start;
    grid_.flood({s}, &deadline);
  } else {
    grid_.flood_from_boundary(mesh.bbox.min, start_, &deadline);
  }
  if (options.block_enclosed && !deadline.hit()) {
    stats_.enclosed_voxels = block_enclosed(mesh, options.start, grid_, &deadline);
    if (stats_.enclosed_voxels > 0 && !deadline.hit()) {
      grid_.clear_reach();
      if (options.start) {
        grid_.flood({s}, &deadline);
      } else {
        start_.reset();
        grid_.flood_from_boundary(mesh.bbox.min, start_, &deadline);
      }
    }
  }
  if (deadline.hit()) {
    // Out of time: what was filled is not verified, so nothing is reachable.
    stats_.timed_out = true;
    grid_.clear_reach();
    start_.reset();
    stats_.enclosed_voxels = 0;
  }
  // Outside the grid: reachable when the flood touches a grid face inside the workspace.
  for (int axis = 0; axis < 3 && !outside_reachable_ && !stats_.timed_out; ++axis) {
    for (int side = 0; side < 2 && !outside_reachable_; ++side) {
      const double face = side ? grid_box.max[axis] : grid_box.min[axis];
      const double wall = side ? workspace.max[axis] : workspace.min[axis];
      if (face == wall) continue;
      outside_reachable_ = grid_.face_reached(axis, side);
    }
  }

  stats_.voxel_size = grid_.cell().maxCoeff();
  stats_.free_distance = free_distance;
  stats_.resolution = 2.0 * free_distance + std::sqrt(3.0) * stats_.voxel_size;
  stats_.dims = grid_.dims();
  stats_.voxels = grid_.voxel_count();
  stats_.active_voxels = grid_.active_voxels();
  stats_.memory_bytes = grid_.memory_bytes();
  stats_.blocked_voxels = stats_.voxels - grid_.free_voxels();
  stats_.reachable_voxels = grid_.reached_voxels();
  stats_.reachable_volume = static_cast<double>(stats_.reachable_voxels) * grid_.cell().prod();
  stats_.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

bool ReachableSpace::contains(const Vec3& p) const {
  VoxelIndex v;
  if (grid_.locate(p, v)) return grid_.voxel_reached(v);
  return outside_reachable_ && p.allFinite() && workspace_.contains(p);
}

void ReachableSpace::reachable_intervals(const Vec3& origin, const Vec3& direction,
                                         double t_near, double t_far,
                                         std::vector<RayInterval>& out, bool first_only) const {
  out.clear();
  double wa = t_near, wb = t_far, ta = t_near, tb = t_far;
  if (!clip_ray_to_box(workspace_, origin, direction, wa, wb)) return;
  const bool in_grid = clip_ray_to_box(grid_.box(), origin, direction, ta, tb);
  // Workspace outside the grid: reachable as a whole or not at all.
  if (outside_reachable_ && (!in_grid || wa < ta)) out.emplace_back(wa, in_grid ? ta : wb);
  if (!in_grid || (first_only && !out.empty())) return;
  grid_.walk(origin, direction, ta, tb, out, first_only);
  if (first_only && !out.empty()) return;
  if (outside_reachable_ && tb < wb) {
    if (!out.empty() && out.back().second >= tb) out.back().second = wb;
    else out.emplace_back(tb, wb);
  }
}

}  // namespace sightline
