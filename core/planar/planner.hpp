#pragma once
// The planar inspection planner: floor plan in, plan out. The 2D counterpart of
// core/planner.hpp with the same stages, statuses and determinism:
//   pieces -> guards (select_planar_guards) -> roadmap (the visibility graph over the start,
//   the guards and the reflex corners) -> all-pairs shortest paths between terminals ->
//   tour (solve_tour on that matrix) -> polyline (the shortest paths between consecutive
//   terminals, joined).
// No shortcutting is needed, unlike in 3D: with clearance 0 the visibility graph gives exact
// Euclidean shortest paths, so each leg is already as short as it can be.
//
// Guards the start cannot reach (another component of the free region) leave the plan as
// unreachable_guards; the boundary only they saw becomes unreachable length. Expected outcomes
// are statuses; only bad parameters throw (ParameterError naming the setting).
#include <cstdint>
#include <optional>
#include <vector>

#include "core/geometry/sensor.hpp"
#include "core/planar/guards.hpp"
#include "core/planar/pieces.hpp"
#include "core/planar/scene.hpp"
#include "core/route/route_options.hpp"
#include "core/stop_condition.hpp"

namespace sightline {

// The wall pieces the coverage is counted on (the planar PatchOptions).
struct PieceOptions {
  // Piece length in metres, > 0; 0 = default_piece_length() (core/planar/pieces.hpp).
  double piece_length = 0.0;

  void validate() const;  // patch_size (the setting is shared with meshes)
};

// The planar planner's options, one type per stage as PlanOptions (core/plan_options.hpp):
// sensor -> pieces -> guards -> improve -> route, and the run's seed, stop and threads. Each
// stage's validate() throws ParameterError naming the setting.
struct PlanarPlanOptions {
  SensorConstraints sensor;
  PieceOptions pieces;
  PlanarGuardOptions guards;  // coverage target, k, limits, clearance (its seed and stop
                              // are the run's, set by the planner)
  ImproveOptions improve;     // after the loop: pruning only (the re-solve and merges are 3D's)
  // The path (start default: the guard nearest the minimum corner of the inspected walls'
  // bounding box); the tour has route.tour_time_limit_s alone.
  RouteOptions<Vec2> route;
  std::uint64_t seed = 1;  // the run's seed (guards and tour)
  // The run's stop: stop.time_limit_s bounds guard selection, counted from its start (pieces
  // and roadmap are quick in 2D; the tour has route.tour_time_limit_s); stop.cancel ends it
  // with status stopped.
  StopOptions stop;
  std::size_t threads = 0;  // the run's worker threads; 0 = all hardware threads

  void validate() const;  // throws ParameterError naming the setting
};

struct PlanarPlanTimings {
  double pieces_ms = 0, guards_ms = 0, roadmap_ms = 0, tour_ms = 0, total_ms = 0;
};

struct PlanarPlan {
  PlanarPieceSet pieces;
  std::optional<PlanarSector> sector;           // the guards' sector (nullopt: omnidirectional)
  PlanarGuardResult guards;                     // reachable guards only (once connected)
  std::vector<PlanarGuard> unreachable_guards;  // guards the start has no path to
  Vec2 start{0, 0};
  bool closed = false;
  // tour = guard ids in visiting order; path = the polyline from the start through every
  // guard (back to the start when closed); path_guard[i] = guard id visited at point i or -1.
  std::vector<std::size_t> tour;
  std::vector<Vec2> path;
  std::vector<std::int64_t> path_guard;
  double path_length = 0.0;       // sum of segment lengths, metres
  double mst_preorder_length = 0.0;
  double improved_length = 0.0;
  double lower_bound = 0.0;
  std::size_t roadmap_nodes = 0;
  std::size_t roadmap_edges = 0;
  PlanarPlanTimings timings;
};

// The box the default start is chosen against: the inspected walls' bounding box (the floor
// plan itself in interior mode, the shapes and not the enclosing rectangle in exterior mode).
Box2 inspected_bounds(const PlanarWorkspace& ws);

PlanarPlan plan_planar_inspection(const PlanarScene& scene, const PlanarPlanOptions& options,
                                  const PlanarGuardProgressCallback& progress = {});

}  // namespace sightline
