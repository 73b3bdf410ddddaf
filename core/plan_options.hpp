#pragma once
// The 3D planner's options, one type per stage, composed into PlanOptions:
//   sensor -> patches -> free_space -> guards (selector + the loop's options) -> improve ->
//   route ->
//   report (bound, audit), and the run's seed, stop and threads.
// Each stage's validate() throws ParameterError naming the setting by its key (`patch_size`);
// the front ends spell the keys their way (--patch-size, patch_size=). Lengths are metres in
// the plan frame, times seconds.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>

#include "core/free_space/reachable_space.hpp"
#include "core/geometry/sensor.hpp"
#include "core/guards/guard_selection.hpp"
#include "core/guards/improve_options.hpp"
#include "core/math.hpp"
#include "core/route/route_options.hpp"
#include "core/stop_condition.hpp"

namespace sightline {

// The surface patches the coverage is counted on.
struct PatchOptions {
  // Patch side in metres, > 0; 0 = default_patch_size() (core/geometry/patches.hpp), grown
  // to fit the patch budget.
  double patch_size = 0.0;

  void validate() const;  // patch_size
};

// The workspace and the reachable free space (core/free_space/reachable_space.hpp) in it.
// The path's start (RouteOptions::start) defines what is reachable.
struct FreeSpaceOptions {
  // The box guards, roadmap and path stay in. nullopt: the mesh's bounding box grown by
  // `margin`. Needs min < max on every axis, finite.
  std::optional<Aabb> workspace;
  double margin = -1.0;  // metres, finite; < 0 = default_margin() (core/planner.hpp)
  // No guard, roadmap node or path point below z = min_altitude (metres, plan frame; with a
  // mission origin z = 0 is its altitude): the workspace's floor is raised to it, which must
  // stay below its top. The start must be above it. nullopt: no floor beyond the workspace's.
  std::optional<double> min_altitude;
  // Metres kept from every surface by guards, roadmap and path; < 0 = default_clearance()
  // (a quarter of the patch size); 0 is allowed (paths may then graze surfaces).
  double clearance = -1.0;
  // Voxel side near surfaces in metres, >= 0 (0 = half the clearance, or a quarter of the
  // patch size when the clearance is 0).
  double voxel_size = 0.0;
  // Memory budget of the sparse grid in bytes, >= 1 (setting free_space_memory, given in MB by
  // the front ends). A grid over it is a ParameterError naming it; it is never coarsened.
  std::size_t memory_budget = ReachableOptions::kDefaultMemoryBudget;
  // A robot from outside may enter space the surface encloses through gaps wider than it
  // (off by default: see core/free_space/enclosed_space.hpp).
  bool enter_enclosed = false;

  // margin, clearance, voxel_size, free_space_memory, workspace, min_altitude.
  void validate() const;
};

enum class GuardMethod { Randomized, Greedy };

// Which selector runs the guard stage: the randomized loop with PlanOptions::guards, or greedy
// set cover over a grid pool (which reads the guards' coverage target and max_guards, and
// PlanOptions::improve's prune).
struct SelectorOptions {
  GuardMethod method = GuardMethod::Randomized;
  std::size_t greedy_pool = 20'000;  // greedy: approximate number of grid points, >= 1

  // guards (greedy: no camera), views_per_point (greedy: single view), pool.
  void validate(const GuardOptions& guards) const;
};

// What the plan reports about itself beyond its guards and path.
struct ReportOptions {
  // Compute Plan::guard_bound (witness and pool LP lower bounds on the guard count; the CLI
  // does).
  bool guard_bound = false;
  // The fractional witness bound's budget is counted work, not time, so it is the same on
  // every machine: kBoundWorkPerRay work units (core/guards/fractional_witness.hpp) per
  // occlusion ray of the guard loop, clamped to [kMinBoundWork, kMaxBoundWork] (about 0.05 to
  // 2 s on one core). guard_bound_time_s >= 0 adds a wall-clock cap in seconds (it stops
  // there, still valid, but then depends on the machine); < 0 = no cap beyond the run's stop.
  double guard_bound_time_s = -1.0;
  static constexpr double kBoundWorkPerRay = 100.0;
  static constexpr std::uint64_t kMinBoundWork = 4'000'000;
  static constexpr std::uint64_t kMaxBoundWork = 150'000'000;
  // Audit the plan's coverage on this many independent surface samples (Plan::audit); 0 = no
  // audit. The CLI asks for kDefaultAuditSamples.
  std::size_t audit_samples = 0;
  static constexpr std::size_t kDefaultAuditSamples = 20'000;

  void validate() const;  // guard_bound_time
};

struct PlanOptions {
  SensorConstraints sensor;
  PatchOptions patches;
  FreeSpaceOptions free_space;
  SelectorOptions selector;
  GuardOptions guards;     // coverage target, k, limits, sampling (its seed and stop are the
                           // run's, set by the planner)
  ImproveOptions improve;  // after the loop: pruning, the re-solve, the merges
  RouteOptions<Vec3> route;
  ReportOptions report;
  // The run's seed: every stage's randomness derives from it (guards, roadmap, tour, bound,
  // audit), so a plan is the same for a seed whatever the thread count.
  std::uint64_t seed = 1;
  // The run's stop: stop.time_limit_s bounds the whole run (every stage takes a share of what
  // is left); stop.cancel ends guard selection with status stopped.
  StopOptions stop;
  std::size_t threads = 0;  // the run's worker threads; 0 = all hardware threads
  // Called as each stage starts ("free space", "guards", "roadmap", "tour"), for progress
  // reports; may be empty.
  std::function<void(const char* stage)> on_stage;

  // Every stage's validate(), and the checks across stages (the start above min_altitude).
  void validate() const;  // throws ParameterError naming the setting
};

}  // namespace sightline
