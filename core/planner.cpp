#include "core/planner.hpp"

#include <chrono>

#include "core/error.hpp"
#include "core/free_space/free_space.hpp"
#include "core/parallel.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/route/inspection_path.hpp"
#include "core/route/shortest_paths.hpp"
#include "core/route/tour.hpp"
#include "core/geometry/visibility.hpp"

namespace sightline {
namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// The default start: the guard nearest the bounding box's minimum corner (deterministic, on
// the model's outside); the box's corner itself when there are no guards.
Vec3 default_start(const Mesh& mesh, const GuardResult& guards) {
  Vec3 best = mesh.bbox.min;
  double best_d = kInf;
  for (const auto& g : guards.guards) {
    const double d = (g.position - mesh.bbox.min).squaredNorm();
    if (d < best_d) best_d = d, best = g.position;
  }
  return best;
}

// Roadmap, shortest-paths graph, tour and the final polyline. Guards the roadmap cannot reach
// leave the plan (their surface becomes unreachable).
void connect_guards(const FreeSpace& space, const VisibilityKernel& kernel, const Mesh& mesh,
                    const PlanOptions& options, Plan& plan) {
  plan.closed = options.closed;
  plan.start = options.start ? *options.start : default_start(mesh, plan.guards);
  // No guard (e.g. a workspace with no free space: everything unreachable) means no path; the
  // default start is then the bounding box's corner, which need not be free, so stop here.
  if (plan.guards.guards.empty() && !options.start) return;
  auto t = std::chrono::steady_clock::now();
  std::vector<Vec3> positions;
  for (const auto& g : plan.guards.guards) positions.push_back(g.position);
  RoadmapOptions ro;
  ro.seed = options.guards.seed;
  const Roadmap roadmap = build_roadmap(space, positions, plan.start, ro);
  plan.roadmap = roadmap.stats;
  // Shortest paths use the roadmap's guard numbering; keep it until the tour is built.
  const ShortestPaths paths = compute_shortest_paths(roadmap);
  plan.timings.roadmap_ms = ms_since(t);

  t = std::chrono::steady_clock::now();
  std::vector<std::size_t> order;
  if (paths.n > 1) {
    const DistanceMatrix d(paths.n, paths.distance);
    TourOptions to;
    to.closed = options.closed;
    to.start = 0;
    to.seed = options.guards.seed;
    to.time_limit_s = options.tour_time_limit_s;
    const TourResult tour = solve_tour(d, to);
    plan.tour_stats = {tour.mst_preorder_length, tour.improved_length, tour.lower_bound};
    order = tour.order;
  } else {
    order = {0};
  }
  const InspectionPath path = build_inspection_path(space, roadmap, paths, order, options.closed);
  plan.timings.tour_ms = ms_since(t);

  // Renumber: guard ids in the plan are positions in the reachable list.
  std::vector<std::int64_t> new_id(positions.size(), -1);
  std::int64_t next = 0;
  for (std::size_t g = 0; g < positions.size(); ++g)
    if (roadmap.guard_reachable[g]) new_id[g] = next++;
  for (std::size_t i = 1; i < order.size(); ++i) {
    plan.tour.push_back(static_cast<std::size_t>(new_id[paths.terminal_guard[order[i]]]));
  }
  plan.path = path.points;
  plan.path_guard.reserve(path.guard.size());
  for (auto g : path.guard) plan.path_guard.push_back(g < 0 ? -1 : new_id[g]);
  plan.path_length = path.path_length;
  plan.unreachable_guards = drop_guards(kernel.patches(), roadmap.unreachable_guards, plan.guards);
  if (plan.guards.status == CoverageStatus::Complete &&
      plan.guards.fraction() < options.guards.coverage_target * (1 - 1e-12)) {
    plan.guards.status = CoverageStatus::Partial;
  }
}

}  // namespace

void PlanOptions::validate() const {
  sensor.validate();
  guards.validate();
  if (std::isnan(patch_size) || patch_size < 0.0 || !std::isfinite(patch_size)) {
    throw ParameterError("--patch-size", "must be a positive number of metres");
  }
  if (std::isnan(margin) || !std::isfinite(margin)) {
    throw ParameterError("--margin", "must be a finite number of metres");
  }
  if (!std::isfinite(clearance) || clearance < 0.0) {
    throw ParameterError("--clearance", "must be a finite number >= 0");
  }
  if (workspace) {
    if (!workspace->min.allFinite() || !workspace->max.allFinite() || workspace->empty() ||
        !(workspace->extent().minCoeff() > 0.0)) {
      throw ParameterError("--workspace", "needs xmin < xmax, ymin < ymax, zmin < zmax, finite");
    }
  }
  if (guards.camera) guards.camera->validate();
  if (method == GuardMethod::Greedy && guards.camera) {
    throw ParameterError("--guards", "greedy selection has no camera orientation; use randomized");
  }
  if (greedy_pool == 0) throw ParameterError("--pool", "must be at least 1");
  if (start && !start->allFinite()) throw ParameterError("--start", "must be finite");
  if (std::isnan(tour_time_limit_s) || !(tour_time_limit_s > 0.0)) {
    throw ParameterError("--tour-time-limit", "must be a positive number of seconds");
  }
}

double default_margin(const Mesh& mesh, const SensorConstraints& sensor) {
  return std::min(0.2 * mesh.bbox.diagonal(), sensor.max_range);
}

Plan plan_inspection(const Mesh& mesh, const PlanOptions& options,
                     const GuardProgressCallback& progress) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  ThreadLimit limit(options.threads);
  Plan plan;
  plan.sensor = options.sensor;
  plan.camera = options.guards.camera;

  auto t = std::chrono::steady_clock::now();
  RayCaster caster(mesh);
  plan.timings.bvh_ms = ms_since(t);

  t = std::chrono::steady_clock::now();
  std::string patch_warning;
  plan.patches =
      make_patches_within_budget(mesh, options.patch_size, options.sensor.max_range, patch_warning);
  if (!patch_warning.empty()) plan.warnings.push_back(patch_warning);
  plan.timings.patches_ms = ms_since(t);

  plan.margin = options.margin >= 0 ? options.margin : default_margin(mesh, options.sensor);
  plan.workspace = options.workspace ? *options.workspace : mesh.bbox.grown(plan.margin);
  const FreeSpace space(caster, mesh, plan.workspace, options.clearance);
  // A start the path cannot leave is the user's mistake; say so before the long guard stage.
  if (options.connect && options.start && !space.is_free(*options.start)) {
    throw ParameterError("--start", "the start is not in free space (outside the workspace, "
                                    "inside a solid or closer than --clearance to a surface)");
  }
  const VisibilityKernel kernel(caster, plan.patches, options.sensor);

  t = std::chrono::steady_clock::now();
  if (options.method == GuardMethod::Greedy) {
    GreedyOptions g;
    g.coverage_target = options.guards.coverage_target;
    g.pool_size = options.greedy_pool;
    g.max_guards = options.guards.max_guards;
    g.time_limit_s = options.guards.time_limit_s;
    g.prune = options.guards.prune;
    plan.guards = select_guards_greedy(kernel, space, g);
  } else {
    plan.guards = select_guards(kernel, space, options.guards, progress);
  }
  plan.timings.guards_ms = ms_since(t);
  if (options.connect) connect_guards(space, kernel, mesh, options, plan);
  plan.timings.total_ms = ms_since(t0);
  return plan;
}

}  // namespace sightline
