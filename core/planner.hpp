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
#include "core/plan_options.hpp"
#include "core/route/roadmap.hpp"
#include "core/stop_condition.hpp"

namespace sightline {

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
  Aabb workspace;                     // after FreeSpaceOptions::min_altitude raised its floor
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
  PlanAudit audit;               // with ReportOptions::audit_samples
  RoadmapStats roadmap;
  PlanTimings timings;
  // e.g. the default patch size grown to fit the budget, objects flipped to face the robot;
  // settings are named as {key} (spell_keys in core/error.hpp spells them for a front end)
  std::vector<std::string> warnings;
};

Plan plan_inspection(const Mesh& mesh, const PlanOptions& options,
                     const GuardProgressCallback& progress = {});

}  // namespace sightline
