#pragma once
// Reachable free space: the part of the workspace a robot of radius `clearance` can get to
// from the start, on a sparse voxel grid (core/free_space/sparse_grid.hpp).
//
//   free      = voxels whose centre is at least clearance + dip from every triangle (exact
//               Euclidean distance; dip = sqrt(c^2 + L^2 / 4) - c for the largest cell side L),
//               whole tiles and blocks further than that from every triangle; works on any
//               triangle soup: open, non-manifold, nested or interpenetrating
//   reachable = 6-connected flood fill of the free units from the start's voxel, or, without a
//               start (the robot comes from outside), from every free voxel on the grid boundary
//   enclosed  = (block_enclosed, a start outside) flooded voxels the surface encloses by
//               winding number, even behind gaps wider than the robot: blocked, and flooded again
// Every reachable voxel centre (and every point of a reachable tile or block) is at least
// clearance + dip from the surface, and the segment between the centres of two face-adjacent
// reachable voxels keeps the clearance along its length, so the voxel graph is a certificate
// of connectivity, not a guess. An opening narrower than 2 clearance always seals; a planar
// slot wider than stats().resolution = 2 (clearance + dip) + sqrt(3) L always lets the flood
// through (it holds a 6-connected layer of free voxel centres).
//
// Resolution: `voxel_size` (0 = the clearance / kVoxelsPerClearance, or `fallback_voxel_size`
// when the clearance is 0). Never coarsened: a grid that needs more than `memory_budget` bytes
// is a ParameterError naming free_space_memory.
//
// Queries are const and lock-free: safe from any number of threads.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/free_space/sparse_grid.hpp"
#include "core/geometry/mesh.hpp"
#include "core/stop_condition.hpp"

namespace sightline {

struct ReachableOptions {
  // Automatic voxels: this many per clearance. Two: an opening wider than about 2.93
  // clearances always passes (2.56 when it is aligned with the grid), while the cost of the
  // band near the surface (area / voxel^2 times its thickness in voxels) stays an eighth of
  // what four per clearance cost.
  static constexpr double kVoxelsPerClearance = 2.0;
  // Default memory budget: 4 GB, a sixth of a 24 GB machine. About 0.3 MB per million active
  // (leaf) voxels, 5 bytes per 64^3 voxels of the grid box, 8 bytes per (triangle, tile) pair
  // while building (SparseFreeGrid::memory_bytes).
  static constexpr std::size_t kDefaultMemoryBudget = std::size_t{4'000'000'000};
  double voxel_size = 0.0;           // metres; 0 = automatic (see above)
  double fallback_voxel_size = 0.0;  // metres; used when voxel_size and clearance are both 0
  std::size_t memory_budget = kDefaultMemoryBudget;  // bytes (--free-space-memory)
  std::optional<Vec3> start;         // none: the flood comes from the workspace boundary
  // Where voxels matter (e.g. the model's box grown by the sensor range): the grid covers only
  // workspace and this box (and the start). Space of the workspace outside the grid has no
  // surface within reach, so it is free; it counts as reachable when the flood reaches the
  // grid's faces that border it. None = the whole workspace.
  std::optional<Aabb> region;
  // A robot that starts outside does not enter space the surface encloses (|generalized
  // winding number| > 0.5), even through gaps wider than it; see enclosed_space.hpp.
  bool block_enclosed = true;
  // The build stops when the deadline passes (checked between chunks of every step): the space is
  // then empty (nothing reachable, no start) and stats().timed_out is set, so nothing is ever
  // placed in space that was not verified. Default: never.
  StopCondition stop;  // its deadline only (the cancel request is not asked)
  // Throws ParameterError("voxel_size" / "free_space_memory") for a value out of range.
  void validate() const;
};

struct ReachableStats {
  double voxel_size = 0.0;            // metres (largest cell side)
  double requested_voxel_size = 0.0;  // the side asked for (cells are at most this)
  // Metres: the narrowest planar opening that surely lets the robot through,
  // 2 (clearance + dip) + sqrt(3) voxel_size; anything narrower than 2 clearance seals.
  double resolution = 0.0;
  double free_distance = 0.0;  // clearance + dip: voxel centres free beyond it (metres)
  VoxelIndex dims{0, 0, 0};
  std::size_t voxels = 0;         // of the grid box (most of them in homogeneous units)
  std::size_t active_voxels = 0;  // in leaves (classified one by one)
  std::size_t memory_bytes = 0;   // the grid's memory
  std::size_t blocked_voxels = 0;
  std::size_t reachable_voxels = 0;
  std::size_t enclosed_voxels = 0;    // blocked as enclosed by the surface (block_enclosed)
  double reachable_volume = 0.0;      // m^3
  bool timed_out = false;  // ReachableOptions::deadline passed: the space is empty
  double build_ms = 0.0;
};

class ReachableSpace {
 public:
  // Throws ParameterError("start") when the start is outside the workspace or in a blocked
  // voxel (not checked once the deadline has passed), ParameterError("free_space_memory")
  // when the grid needs more than the memory budget, ParameterError("workspace") for an
  // empty box.
  ReachableSpace(const Mesh& mesh, const Aabb& workspace, double clearance,
                 const ReachableOptions& options);

  // p lies in a reachable voxel (or, outside the grid, in reachable workspace).
  bool contains(const Vec3& p) const;
  // The parts of the ray origin + t * direction, t in [t_near, t_far], that run through
  // reachable voxels, as sorted disjoint intervals (adjacent voxels merged). `direction` need
  // not be unit; t is in its units. With first_only, stops at the first reachable voxel: out
  // then holds one interval, the start of the first part (enough to ask "does it meet any?").
  void reachable_intervals(const Vec3& origin, const Vec3& direction, double t_near,
                           double t_far, std::vector<RayInterval>& out,
                           bool first_only = false) const;

  // The path's start: the given one, or the centre of the free boundary voxel nearest the
  // anchor (the model's bounding-box minimum corner). Empty when nothing is reachable.
  const std::optional<Vec3>& start() const { return start_; }
  // The voxels: free / blocked and reached units.
  const SparseFreeGrid& grid() const { return grid_; }
  const ReachableStats& stats() const { return stats_; }
  double clearance() const { return clearance_; }
  const Aabb& workspace() const { return workspace_; }
  // Every unblocked voxel is reachable: no enclosed cavity, no sealed room (then a patch is
  // unreachable only through occlusion, range or incidence, never through connectivity).
  bool all_free_reachable() const {
    return stats_.reachable_voxels + stats_.blocked_voxels == stats_.voxels;
  }
  // Kept for callers: the grid is never coarsened, so this is empty.
  const std::string& warning() const { return warning_; }

 private:
  SparseFreeGrid grid_;
  std::optional<Vec3> start_;
  Aabb workspace_;
  bool outside_reachable_ = false;  // the workspace outside the grid (see region)
  ReachableStats stats_;
  double clearance_ = 0.0;
  std::string warning_;
};

}  // namespace sightline
