#include "core/free_space/reachable_space.hpp"

#include <chrono>
#include <cstdio>

#include "core/error.hpp"
#include "core/free_space/enclosed_space.hpp"
#include "core/free_space/flood_fill.hpp"
#include "core/free_space/surface_raster.hpp"
#include "core/geometry/ray_box.hpp"

namespace sightline {
namespace {

// Voxels per axis for cells of side at most h (at least one per axis).
VoxelIndex dims_for(const Aabb& box, double h) {
  VoxelIndex d;
  for (int i = 0; i < 3; ++i) {
    const double n = std::ceil(box.extent()[i] / h * (1.0 - 1e-12));
    d[i] = static_cast<std::int64_t>(std::clamp(n, 1.0, 1.0e9));
  }
  return d;
}

double product(const VoxelIndex& d) {
  return static_cast<double>(d[0]) * static_cast<double>(d[1]) * static_cast<double>(d[2]);
}

std::string metres(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g m", v);
  return buf;
}

// Seeds for a flood from every unblocked voxel on the grid's six faces. The fill takes whole
// runs along x, so one seed per open run of the rows on the y and z faces and the two end
// voxels of every other row suffice (far fewer than every face voxel). `nearest` gets the
// centre of the unblocked face voxel nearest `anchor` (none when every face voxel is blocked).
std::vector<VoxelIndex> boundary_seeds(const VoxelGrid& blocked, const Vec3& anchor,
                                       std::optional<Vec3>& nearest) {
  const VoxelIndex& n = blocked.dims();
  std::vector<VoxelIndex> out;
  out.reserve(static_cast<std::size_t>(2 * n[1] * n[2]));
  double best = kInf;
  VoxelIndex v;
  for (v[2] = 0; v[2] < n[2]; ++v[2]) {
    for (v[1] = 0; v[1] < n[1]; ++v[1]) {
      const bool face = v[2] == 0 || v[2] == n[2] - 1 || v[1] == 0 || v[1] == n[1] - 1;
      bool open_before = false;
      for (v[0] = 0; v[0] < n[0]; v[0] += (face || v[0] == n[0] - 1) ? 1 : n[0] - 1) {
        const bool open = !blocked.test(v);
        if (open) {
          if (!face || !open_before) out.push_back(v);
          const Vec3 c = blocked.centre(v);
          const double d = (c - anchor).squaredNorm();
          if (d < best) best = d, nearest = c;
        }
        open_before = open;
      }
    }
  }
  return out;
}

}  // namespace

void ReachableOptions::validate() const {
  if (!std::isfinite(voxel_size) || voxel_size < 0.0) {
    throw ParameterError("voxel_size", "must be a finite number of metres >= 0 (0 = automatic)");
  }
  if (max_voxels < 1) throw ParameterError("max_voxels", "must be at least 1");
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
             : clearance > 0.0        ? clearance
                                      : options.fallback_voxel_size;
  if (!(h > 0.0) || !std::isfinite(h)) h = workspace.extent().maxCoeff() / 64.0;
  stats_.requested_voxel_size = h;
  const double budget = static_cast<double>(options.max_voxels);
  VoxelIndex dims = dims_for(grid_box, h);
  if (product(dims) > budget) {
    if (options.voxel_size > 0.0) {
      throw ParameterError("voxel_size", "a voxel size of " + metres(h) + " needs " +
                                             std::to_string(static_cast<long long>(product(dims))) +
                                             " voxels over the workspace, more than {max_voxels} " +
                                             std::to_string(options.max_voxels));
    }
    // Grow the cells until the grid fits (ceil can need a few steps).
    while (product(dims) > budget) {
      h *= std::max(1.001, std::cbrt(product(dims) / budget));
      dims = dims_for(grid_box, h);
    }
    stats_.coarsened = true;
    warning_ = "free space: voxels of " + metres(stats_.requested_voxel_size) + " would need " +
               std::to_string(static_cast<long long>(product(dims_for(grid_box, stats_.requested_voxel_size)))) +
               " voxels (budget " + std::to_string(options.max_voxels) + "); using " + metres(h) +
               ", so openings narrower than about " + metres(2.0 * clearance + h) +
               " count as sealed (raise --max-voxels or shrink --workspace to resolve them)";
  }
  blocked_ = VoxelGrid(grid_box, dims);
  VoxelIndex s;
  if (options.start &&
      (!workspace.contains(*options.start) || !blocked_.locate(*options.start, s))) {
    throw ParameterError("start", "the start lies outside the workspace");
  }
  DeadlineLatch deadline(options.deadline);
  rasterise_surface(mesh, clearance, blocked_, &deadline);

  std::vector<VoxelIndex> seeds;
  if (deadline.hit()) {
    // Nothing below runs: the grid is incomplete.
  } else if (options.start) {
    if (blocked_.test(s)) {
      throw ParameterError("start", "the start is in blocked space: within {clearance} (" +
                                        metres(clearance) +
                                        ") of a surface at a voxel size "
                                        "of " +
                                        metres(blocked_.cell().maxCoeff()));
    }
    seeds.push_back(s);
    start_ = *options.start;
  } else {
    seeds = boundary_seeds(blocked_, mesh.bbox.min, start_);
  }
  reachable_ = flood_fill(blocked_, seeds, &deadline);
  if (options.block_enclosed && !deadline.hit()) {
    stats_.enclosed_voxels = block_enclosed(mesh, options.start, reachable_, blocked_, &deadline);
    if (stats_.enclosed_voxels > 0 && !deadline.hit()) {
      if (!options.start) start_.reset(), seeds = boundary_seeds(blocked_, mesh.bbox.min, start_);
      reachable_ = flood_fill(blocked_, seeds, &deadline);
    }
  }
  if (deadline.hit()) {
    // Out of time: what was filled is not verified, so nothing is reachable.
    stats_.timed_out = true;
    reachable_ = VoxelGrid(grid_box, dims);
    start_.reset();
    stats_.enclosed_voxels = 0;
  }
  // Outside the grid: reachable when the flood touches a grid face inside the workspace.
  const VoxelIndex& n = blocked_.dims();
  for (int axis = 0; axis < 3 && !outside_reachable_; ++axis) {
    for (int side = 0; side < 2 && !outside_reachable_; ++side) {
      const double face = side ? grid_box.max[axis] : grid_box.min[axis];
      const double wall = side ? workspace.max[axis] : workspace.min[axis];
      if (face == wall) continue;
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      VoxelIndex v;
      v[axis] = side ? n[axis] - 1 : 0;
      for (v[a] = 0; v[a] < n[a] && !outside_reachable_; ++v[a])
        for (v[b] = 0; v[b] < n[b] && !outside_reachable_; ++v[b])
          outside_reachable_ = reachable_.test(v);
    }
  }

  stats_.voxel_size = blocked_.cell().maxCoeff();
  stats_.dims = dims;
  stats_.voxels = blocked_.voxel_count();
  stats_.blocked_voxels = blocked_.count();
  stats_.reachable_voxels = reachable_.count();
  stats_.reachable_volume = static_cast<double>(stats_.reachable_voxels) * blocked_.voxel_volume();
  stats_.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

bool ReachableSpace::contains(const Vec3& p) const {
  VoxelIndex v;
  if (reachable_.locate(p, v)) return reachable_.test(v);
  return outside_reachable_ && p.allFinite() && workspace_.contains(p);
}

void ReachableSpace::reachable_intervals(const Vec3& origin, const Vec3& direction,
                                         double t_near, double t_far,
                                         std::vector<RayInterval>& out, bool first_only) const {
  out.clear();
  double wa = t_near, wb = t_far, ta = t_near, tb = t_far;
  if (!clip_ray_to_box(workspace_, origin, direction, wa, wb)) return;
  const bool in_grid = clip_ray_to_box(reachable_.box(), origin, direction, ta, tb);
  // Workspace outside the grid: reachable as a whole or not at all.
  if (outside_reachable_ && (!in_grid || wa < ta)) out.emplace_back(wa, in_grid ? ta : wb);
  if (!in_grid || (first_only && !out.empty())) return;
  walk_grid(origin, direction, ta, tb, out, first_only);
  if (first_only && !out.empty()) return;
  if (outside_reachable_ && tb < wb) {
    if (!out.empty() && out.back().second >= tb) out.back().second = wb;
    else out.emplace_back(tb, wb);
  }
}

void ReachableSpace::walk_grid(const Vec3& origin, const Vec3& direction, double ta, double tb,
                               std::vector<RayInterval>& out, bool first_only) const {
  const Aabb& box = reachable_.box();
  // Amanatides-Woo traversal from the voxel at the midpoint of the first step.
  const Vec3& cell = reachable_.cell();
  VoxelIndex v;
  double t_next[3], t_step[3];
  std::int64_t step[3];
  const Vec3 p = origin + ta * direction;
  for (int i = 0; i < 3; ++i) {
    v[i] = reachable_.clamp_axis(i, p[i]);
    if (direction[i] > 0.0) {
      step[i] = 1;
      t_next[i] = (box.min[i] + static_cast<double>(v[i] + 1) * cell[i] - origin[i]) / direction[i];
      t_step[i] = cell[i] / direction[i];
    } else if (direction[i] < 0.0) {
      step[i] = -1;
      t_next[i] = (box.min[i] + static_cast<double>(v[i]) * cell[i] - origin[i]) / direction[i];
      t_step[i] = -cell[i] / direction[i];
    } else {
      step[i] = 0;
      t_next[i] = kInf;
      t_step[i] = kInf;
    }
  }
  double t = ta;
  while (t <= tb && reachable_.inside(v)) {
    const int axis = t_next[0] < t_next[1] ? (t_next[0] < t_next[2] ? 0 : 2)
                                           : (t_next[1] < t_next[2] ? 1 : 2);
    const double t_exit = std::min(tb, std::max(t, t_next[axis]));
    if (reachable_.test(v)) {
      if (!out.empty() && out.back().second >= t) out.back().second = t_exit;
      else out.emplace_back(t, t_exit);
      if (first_only) return;
    }
    if (t_next[axis] > tb) break;
    t = t_exit;
    v[axis] += step[axis];
    t_next[axis] += t_step[axis];
  }
}

}  // namespace sightline
