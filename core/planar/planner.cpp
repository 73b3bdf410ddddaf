#include "core/planar/planner.hpp"

#include <chrono>
#include <cmath>

#include "core/elapsed.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/planar/roadmap.hpp"
#include "core/route/distance_matrix.hpp"
#include "core/route/tour.hpp"

namespace sightline {
namespace {

// As in 3D (planner.cpp): the guard nearest the bounding box's minimum corner, a deterministic
// choice on the plan's edge - but only among the guards of the component of the free region
// whose guards see the most wall (with several components, e.g. a courtyard in exterior mode,
// the nearest guard could otherwise sit in a small pocket and strand every other guard).
// `dist` holds shortest paths between the guards themselves.
std::size_t default_start_guard(const PlanarWorkspace& ws, const PlanarGuardResult& guards,
                                const PlanarDistances& dist) {
  const std::size_t n = guards.guards.size();
  // Visible sets of different components are disjoint at clearance 0 (two viewpoints that see
  // one point are joined through it), so summed new lengths are each component's coverage.
  std::vector<double> component_length(n, 0.0);
  for (std::size_t g = 0; g < n; ++g)
    for (std::size_t h = 0; h < n; ++h)
      if (std::isfinite(dist.at(g, h))) component_length[g] += guards.guards[h].new_length;
  double best_len = -1.0;
  for (std::size_t g = 0; g < n; ++g) best_len = std::max(best_len, component_length[g]);
  const Vec2 corner = inspected_bounds(ws).min;
  std::size_t best = n;
  double best_d = kInf;
  for (std::size_t g = 0; g < n; ++g) {
    if (component_length[g] < best_len) continue;
    const double d = (guards.guards[g].position - corner).squaredNorm();
    if (d < best_d) best_d = d, best = g;
  }
  return best;
}

// Removes the guards with keep[g] == 0: the boundary only they saw becomes unreachable (no
// viewpoint the robot can get to sees it), then coverage and new lengths are recomputed.
std::vector<PlanarGuard> drop_planar_guards(const PlanarVisibility& kernel,
                                            const std::vector<std::uint8_t>& keep,
                                            const PlanarGuardOptions& options,
                                            PlanarGuardResult& result) {
  std::vector<std::uint32_t> indices;
  for (std::size_t g = 0; g < result.guards.size(); ++g)
    if (!keep[g]) indices.push_back(static_cast<std::uint32_t>(g));
  // What only the dropped guards saw is marked first; casting the kept guards' sets again then
  // tallies coverage and clears every mark a kept guard sees.
  return result.drop(indices, [&](const std::vector<PlanarGuard>& dropped) {
    std::vector<std::uint8_t> seen_by_kept(kernel.pieces().count(), 0);
    for (const PlanarGuard& g : result.guards)
      for (auto id : g.seen) seen_by_kept[id] = 1;
    for (const PlanarGuard& g : dropped)
      for (auto id : g.seen)
        if (!seen_by_kept[id]) result.unreachable[id] = 1;
    finish_planar_guards(kernel, /*prune=*/false, result,
                         options.sector ? &*options.sector : nullptr);
  });
}

// Roadmap, shortest paths, tour and polyline. With a given start the roadmap's terminals are
// the start then the guards; with the default start they are the guards alone and the start is
// one of them (chosen once their components are known).
void connect_planar_guards(const PlanarScene& scene, const PlanarVisibility& kernel,
                           const PlanarPlanOptions& options, PlanarPlan& plan) {
  plan.closed = options.route.closed;
  const std::size_t guard_count = plan.guards.guards.size();
  if (guard_count == 0 && !options.route.start) {
    // Nothing to travel to, and no point the robot must start from: no path.
    plan.start = inspected_bounds(scene.workspace()).min;
    return;
  }
  if (options.route.start && !scene.is_free(*options.route.start, options.guards.clearance)) {
    throw ParameterError("start",
                         "the start is not in the free region (outside the floor "
                         "plan, inside a wall or closer than {clearance} to one)");
  }

  auto t = std::chrono::steady_clock::now();
  std::vector<Vec2> terminals;
  if (options.route.start) terminals.push_back(*options.route.start);
  const std::size_t first_guard = terminals.size();  // terminal of guard g = first_guard + g
  for (const auto& g : plan.guards.guards) terminals.push_back(g.position);
  PlanarRoadmapOptions ro;
  ro.clearance = options.guards.clearance;
  const PlanarRoadmap roadmap = build_planar_roadmap(scene, terminals, ro);
  const PlanarDistances dist = planar_shortest_paths(roadmap);
  plan.roadmap_nodes = roadmap.nodes.size();
  plan.roadmap_edges = roadmap.edge_count;
  plan.timings.roadmap_ms = elapsed_ms(t);

  t = std::chrono::steady_clock::now();
  const std::size_t start_terminal =
      options.route.start ? 0 : default_start_guard(scene.workspace(), plan.guards, dist);
  plan.start = terminals[start_terminal];
  // Matrix index -> terminal: the start, then the guards it reaches in guard order (the start
  // guard itself included, at distance 0, so the path records its visit). The tour runs over
  // these only because DistanceMatrix holds finite entries.
  std::vector<std::uint8_t> keep(guard_count, 0);
  std::vector<std::size_t> term{start_terminal};
  for (std::size_t g = 0; g < guard_count; ++g) {
    if (std::isfinite(dist.at(start_terminal, first_guard + g))) {
      keep[g] = 1;
      term.push_back(first_guard + g);
    }
  }
  const std::size_t n = term.size();
  std::vector<std::size_t> order{0};
  if (n > 1) {
    std::vector<double> m(n * n);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        // Dijkstra runs from each end separately; taking the smaller keeps the matrix exactly
        // symmetric whatever the round-off along the two directions.
        m[i * n + j] = i == j ? 0.0 : std::min(dist.at(term[i], term[j]), dist.at(term[j], term[i]));
    TourOptions to;
    to.closed = options.route.closed;
    to.start = 0;
    to.seed = options.seed;
    to.stop = StopCondition::within(options.route.tour_time_limit_s);
    const TourResult tour = solve_tour(DistanceMatrix(n, std::move(m)), to);
    plan.mst_preorder_length = tour.mst_preorder_length;
    plan.improved_length = tour.improved_length;
    plan.lower_bound = tour.lower_bound;
    order = tour.order;
  }

  // Guard ids in the plan are positions in the reachable list = matrix index - 1.
  plan.path = {plan.start};
  plan.path_guard = {-1};
  auto leg = [&](std::size_t from, std::size_t to, std::int64_t guard_id) {
    const std::vector<Vec2> piece = dist.path(roadmap, term[from], term[to]);
    plan.path.insert(plan.path.end(), piece.begin() + 1, piece.end());
    plan.path_guard.resize(plan.path.size(), -1);
    // A zero-length leg (a guard at the start, two guards at one point) still records the
    // visit as its own point, so every guard appears in the path.
    if (piece.size() == 1) {
      plan.path.push_back(piece.front());
      plan.path_guard.push_back(-1);
    }
    plan.path_guard.back() = guard_id;
  };
  for (std::size_t k = 1; k < order.size(); ++k) {
    leg(order[k - 1], order[k], static_cast<std::int64_t>(order[k] - 1));
    plan.tour.push_back(order[k] - 1);
  }
  if (options.route.closed && order.size() > 1) leg(order.back(), 0, -1);
  plan.path_length = 0.0;
  for (std::size_t i = 1; i < plan.path.size(); ++i)
    plan.path_length += (plan.path[i] - plan.path[i - 1]).norm();
  plan.timings.tour_ms = elapsed_ms(t);

  plan.unreachable_guards = drop_planar_guards(kernel, keep, options.guards, plan.guards);
  plan.guards.finish(options.guards.coverage_target);
}

}  // namespace

void PieceOptions::validate() const {
  if (!std::isfinite(piece_length) || piece_length < 0.0) {
    throw ParameterError("patch_size", "must be a positive number of metres");
  }
}

void PlanarPlanOptions::validate() const {
  sensor.validate();
  guards.validate();
  improve.validate();
  stop.validate();
  pieces.validate();
  route.validate();
}

Box2 inspected_bounds(const PlanarWorkspace& ws) {
  Box2 box;
  for (const auto& e : ws.edges()) {
    if (!e.inspect) continue;
    box.add(ws.vertices()[e.a]);
    box.add(ws.vertices()[e.b]);
  }
  return box.empty() ? ws.bounds() : box;
}

PlanarPlan plan_planar_inspection(const PlanarScene& scene, const PlanarPlanOptions& options,
                                  const PlanarGuardProgressCallback& progress) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  ThreadLimit limit(options.threads);
  PlanarPlan plan;
  plan.sector = options.guards.sector;

  auto t = std::chrono::steady_clock::now();
  const double len = options.pieces.piece_length > 0
                         ? options.pieces.piece_length
                         : default_piece_length(scene.workspace(), options.sensor.max_range);
  plan.pieces = make_pieces(scene.workspace(), len);
  plan.timings.pieces_ms = elapsed_ms(t);

  const PlanarVisibility kernel(scene, plan.pieces, options.sensor);
  t = std::chrono::steady_clock::now();
  PlanarGuardOptions guards = options.guards;
  guards.seed = options.seed;
  guards.stop = options.stop.start(t);  // counted from here: pieces are quick, the tour has its own
  plan.guards = select_planar_guards(kernel, guards, options.improve, progress);
  plan.timings.guards_ms = elapsed_ms(t);
  // A stopped run (StopOptions::cancel) ends here, as in 3D.
  if (options.route.connect && plan.guards.status != CoverageStatus::Stopped)
    connect_planar_guards(scene, kernel, options, plan);
  plan.timings.total_ms = elapsed_ms(t0);
  return plan;
}

}  // namespace sightline
