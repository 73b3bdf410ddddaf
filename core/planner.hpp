#pragma once
// The inspection planner: mesh in, plan out. Builds the ray caster, patches and free space,
// selects guards (randomized loop or greedy set cover) and reports every stage's time.
// Expected outcomes (partial coverage, unreachable surface, limits) are statuses in the plan;
// only invalid parameters throw (ParameterError naming the setting).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/free_space/prepare.hpp"
#include "core/free_space/reachable_space.hpp"
#include "core/geometry/mesh.hpp"
#include "core/geometry/patches.hpp"
#include "core/geometry/sensor.hpp"
#include "core/guards/greedy_guards.hpp"
#include "core/guards/guard_bound.hpp"
#include "core/guards/guard_selection.hpp"
#include "core/route/roadmap.hpp"
#include "core/stop_condition.hpp"

namespace sightline {

enum class GuardMethod { Randomized, Greedy };

struct PlanOptions {
  SensorConstraints sensor;
  GuardOptions guards;  // coverage target, k, limits, sampling, pruning (its seed
                        // and stop are the run's, set by the planner)
  GuardMethod method = GuardMethod::Randomized;
  std::size_t greedy_pool = 20'000;
  double patch_size = 0.0;      // metres; 0 = default_patch_size(), grown to fit the budget
  std::optional<Aabb> workspace;  // default: the bounding box grown by `margin`
  // No guard, roadmap node or path point below z = min_altitude (metres, plan frame; with a
  // mission origin z = 0 is its altitude): the workspace's floor is raised to it. The start
  // must be above it. nullopt: no floor beyond the workspace's.
  std::optional<double> min_altitude;
  double margin = -1.0;         // metres; < 0 = default_margin()
  // Metres kept from every surface by guards, roadmap and path; < 0 = default_clearance()
  // (a quarter of the patch size); 0 is allowed (paths may then graze surfaces).
  double clearance = -1.0;
  // Reachable free space (see core/free_space/reachable_space.hpp): voxel side near surfaces in
  // metres (0 = half the clearance, or a quarter of the patch size when the
  // clearance is 0) and its memory budget in bytes (over it: ParameterError naming
  // --free-space-memory; the grid is never coarsened).
  double voxel_size = 0.0;
  std::size_t free_space_memory = ReachableOptions::kDefaultMemoryBudget;
  // A robot from outside may enter space the surface encloses through gaps wider than it
  // (off by default: see core/free_space/enclosed_space.hpp; --enter-enclosed).
  bool enter_enclosed = false;
  std::size_t threads = 0;      // 0 = all hardware threads
  // Path: an open path from `start` or a closed tour back to it. The start defines the inside:
  // the reachable space is what can be reached from it (a room, a tank, a duct). Default: the
  // robot comes from outside; reachable space is flooded from the whole workspace boundary
  // and the path starts at the free boundary point nearest the bounding box's minimum corner.
  std::optional<Vec3> start;
  bool closed = false;
  bool connect = true;          // false: guards only, no roadmap or tour
  double tour_time_limit_s = 30.0;
  // The run's seed: every stage's randomness derives from it (guards, roadmap, tour, bound,
  // audit), so a plan is the same for a seed whatever the thread count.
  std::uint64_t seed = 1;
  // The run's stop: stop.time_limit_s bounds the whole run (every stage takes a share of what
  // is left); stop.cancel ends guard selection with status stopped.
  StopOptions stop;
  // Called as each stage starts ("free space", "guards", "roadmap", "tour"), for progress
  // reports; may be empty.
  std::function<void(const char* stage)> on_stage;
  bool guard_bound = false;     // compute Plan::guard_bound (witness and pool LP bounds; the CLI does)
  // The fractional witness bound's budget is counted work, not time, so it is the same on
  // every machine: kBoundWorkPerRay work units (core/guards/fractional_witness.hpp) per
  // occlusion ray of the guard loop, clamped to [kMinBoundWork, kMaxBoundWork] (about 0.05 to
  // 2 s on one core). guard_bound_time_s >= 0
  // adds a wall-clock cap in seconds (it stops there, still valid, but then depends on the
  // machine); < 0 = no cap beyond the whole run's time limit.
  double guard_bound_time_s = -1.0;
  static constexpr double kBoundWorkPerRay = 100.0;
  static constexpr std::uint64_t kMinBoundWork = 4'000'000;
  static constexpr std::uint64_t kMaxBoundWork = 150'000'000;
  // Audit the plan's coverage on independent surface samples (Plan::audit); 0 = no audit. The
  // CLI asks for kDefaultAuditSamples.
  std::size_t audit_samples = 0;
  static constexpr std::size_t kDefaultAuditSamples = 20'000;

  void validate() const;  // throws ParameterError naming the setting
};

// Default workspace margin: 20% of the bounding-box diagonal, but no more than the sensor
// range (a viewpoint further than the range from every surface sees nothing).
double default_margin(const Mesh& mesh, const SensorConstraints& sensor);

// default_clearance(patch_size): core/free_space/prepare.hpp.

struct PlanTimings {
  double bvh_ms = 0, patches_ms = 0, free_space_ms = 0, guards_ms = 0, roadmap_ms = 0,
         tour_ms = 0, total_ms = 0;
};

// The plan's coverage measured again by core/audit (its own samples and plain rays).
struct PlanAudit {
  double coverage = 0.0;        // fraction of the surface area
  double standard_error = 0.0;  // binomial
  std::size_t samples = 0;      // 0: not audited
  std::size_t rays = 0;
  double ms = 0.0;
  // With views_per_point K >= 2: the fraction meeting the rule (K views, a pair within the
  // angles) on the same samples, and its binomial standard error.
  bool views_counted = false;
  double views_coverage = 0.0;
  double views_standard_error = 0.0;
};

struct TourStats {
  double mst_preorder_length = 0.0;  // the paper's MST pre-order walk, on shortest-path lengths
  double improved_length = 0.0;      // after 2-opt / Or-opt, same metric
  double lower_bound = 0.0;          // Held-Karp 1-tree bound on the same metric
};

struct Plan {
  PatchSet patches;
  SensorConstraints sensor;           // the constraints it was planned with
  std::optional<CameraModel> camera;  // the guards' camera (nullopt: omnidirectional)
  Aabb workspace;                     // after PlanOptions::min_altitude raised its floor
  double margin = 0.0;
  double clearance = 0.0;        // the clearance used (metres)
  ReachableStats free_space;     // the reachable voxels
  GuardResult guards;            // reachable guards only (once connected)
  std::vector<Guard> unreachable_guards;  // guards no collision-free path reaches
  // The path (empty when not connected): tour = guard ids in visiting order; path = the
  // polyline from start to end through every guard; path_guard[i] = guard id at point i or -1.
  Vec3 start = Vec3::Zero();
  bool closed = false;
  std::vector<std::size_t> tour;
  std::vector<Vec3> path;
  std::vector<std::int64_t> path_guard;
  double path_length = 0.0;
  TourStats tour_stats;
  GuardBound guard_bound;        // lower bounds on the guard count (core/guards/guard_bound.hpp)
  PlanAudit audit;               // with PlanOptions::audit_samples
  RoadmapStats roadmap;
  PlanTimings timings;
  // e.g. the default patch size grown to fit the budget, objects flipped to face the robot
  std::vector<std::string> warnings;
};

Plan plan_inspection(const Mesh& mesh, const PlanOptions& options,
                     const GuardProgressCallback& progress = {});

}  // namespace sightline
