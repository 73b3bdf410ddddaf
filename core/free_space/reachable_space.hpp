#pragma once
// Reachable free space: the part of the workspace a robot of radius `clearance` can get to
// from the start, on a voxel grid.
//
//   blocked   = voxels whose box grown by the clearance meets a triangle (exact overlap test;
//               works on any triangle soup: open, non-manifold, nested or interpenetrating)
//   reachable = 6-connected flood fill of the unblocked voxels from the start's voxel, or,
//               without a start (the robot comes from outside), from every unblocked voxel on
//               the workspace boundary
//   enclosed  = (block_enclosed, a start outside) flooded voxels the surface encloses by
//               winding number, even behind gaps wider than the robot: blocked, and flooded again
// A hole narrower than the clearance (plus up to one voxel) seals; a wider passage lets the
// flood through. Every point of a reachable voxel is at least `clearance` from the surface
// (Euclidean), and two face-adjacent reachable voxels form a box that is clear as a whole, so
// the voxel graph is a certificate of connectivity, not a guess.
//
// Resolution: `voxel_size` (0 = the clearance, or `fallback_voxel_size` when the clearance is
// 0). When that would need more than `max_voxels` voxels the voxels are coarsened until the
// grid fits, with a warning: coarser voxels only seal more, they never leak.
//
// Queries are const and lock-free: safe from any number of threads.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/deadline.hpp"
#include "core/free_space/voxel_grid.hpp"
#include "core/geometry/mesh.hpp"

namespace sightline {

struct ReachableOptions {
  double voxel_size = 0.0;           // metres; 0 = automatic (see above)
  double fallback_voxel_size = 0.0;  // metres; used when voxel_size and clearance are both 0
  std::size_t max_voxels = std::size_t{1} << 20;  // 128 KB per bit grid
  std::optional<Vec3> start;         // none: the flood comes from the workspace boundary
  // Where voxels matter (e.g. the model's box grown by the sensor range): the grid covers only
  // workspace and this box (and the start). Space of the workspace outside the grid has no
  // surface within reach, so it is free; it counts as reachable when the flood reaches the
  // grid's faces that border it. None = the whole workspace.
  std::optional<Aabb> region;
  // A robot that starts outside does not enter space the surface encloses (|generalized
  // winding number| > 0.5), even through gaps wider than it; see enclosed_space.hpp.
  bool block_enclosed = true;
  // The build stops when this passes (checked between chunks of every step): the space is then
  // empty (nothing reachable, no start) and stats().timed_out is set, so nothing is ever
  // placed in space that was not verified. Default: never.
  Deadline deadline;
  // Throws ParameterError("voxel_size" / "max_voxels") for a value out of range.
  void validate() const;
};

struct ReachableStats {
  double voxel_size = 0.0;            // metres (largest cell side)
  double requested_voxel_size = 0.0;  // before coarsening
  VoxelIndex dims{0, 0, 0};
  std::size_t voxels = 0;
  std::size_t blocked_voxels = 0;
  std::size_t reachable_voxels = 0;
  std::size_t enclosed_voxels = 0;    // blocked as enclosed by the surface (block_enclosed)
  double reachable_volume = 0.0;  // m^3
  bool coarsened = false;
  bool timed_out = false;  // ReachableOptions::deadline passed: the space is empty
  double build_ms = 0.0;
};

// A closed parameter interval [first, second] along a ray.
using RayInterval = std::pair<double, double>;

class ReachableSpace {
 public:
  // Throws ParameterError("start") when the start is outside the workspace or in a blocked
  // voxel (not checked once the deadline has passed), ParameterError("voxel_size") when an explicit
  // voxel size needs more than max_voxels voxels, ParameterError("workspace") for an empty box.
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
  const VoxelGrid& blocked() const { return blocked_; }
  const VoxelGrid& reachable() const { return reachable_; }
  const ReachableStats& stats() const { return stats_; }
  double clearance() const { return clearance_; }
  const Aabb& workspace() const { return workspace_; }
  // Every unblocked voxel is reachable: no enclosed cavity, no sealed room (then a patch is
  // unreachable only through occlusion, range or incidence, never through connectivity).
  bool all_free_reachable() const {
    return stats_.reachable_voxels + stats_.blocked_voxels == stats_.voxels;
  }
  // Non-empty when the grid was coarsened (what and why, for the user).
  const std::string& warning() const { return warning_; }

 private:
  // Amanatides-Woo walk of the grid over [ta, tb] (inside the grid box), appending reachable
  // parts to out (merged with its last interval when they touch).
  void walk_grid(const Vec3& origin, const Vec3& direction, double ta, double tb,
                 std::vector<RayInterval>& out, bool first_only) const;

  VoxelGrid blocked_;
  VoxelGrid reachable_;
  std::optional<Vec3> start_;
  Aabb workspace_;
  bool outside_reachable_ = false;  // the workspace outside the grid (see region)
  ReachableStats stats_;
  double clearance_ = 0.0;
  std::string warning_;
};

}  // namespace sightline
