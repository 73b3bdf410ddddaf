#include "core/planner.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <optional>

#include "core/audit/claim_check.hpp"
#include "core/audit/coverage_audit.hpp"
#include "core/elapsed.hpp"
#include "core/error.hpp"
#include "core/free_space/free_space.hpp"
#include "core/free_space/prepare.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/start_in_material.hpp"
#include "core/geometry/visibility.hpp"
#include "core/guards/hand_back.hpp"
#include "core/parallel.hpp"
#include "core/route/inspection_path.hpp"
#include "core/route/shortest_paths.hpp"
#include "core/route/tour.hpp"

namespace sightline {
namespace {

// Roadmap, shortest-paths graph, tour and the final polyline. Guards the roadmap cannot reach
// leave the plan; the surface only they saw goes back to the loop (up to kHandBackRounds times)
// and becomes unreachable only when no reachable candidate sees it.
constexpr int kHandBackRounds = 2;
void connect_guards(const FreeSpace& space, const VisibilityKernel& kernel,
                    const PlanOptions& options, const StopCondition& run, Plan& plan) {
  plan.closed = options.route.closed;
  // No reachable start (the whole workspace boundary is blocked) or no guard: no path.
  if (!space.reachable()->start() || (plan.guards.guards.empty() && !options.route.start)) return;
  auto t = std::chrono::steady_clock::now();
  std::vector<Vec3> positions;
  for (const auto& g : plan.guards.guards) positions.push_back(g.position);
  RoadmapOptions ro;
  ro.seed = options.seed;
  // Half of what the time limit leaves; the voxel links after sampling are quick.
  ro.stop = run.deadline_only().share(0.5);
  if (options.on_stage) options.on_stage("roadmap");
  Roadmap roadmap = build_roadmap(space, positions, plan.start, ro);
  // Guards no path reaches give their surface back to the loop, whose candidates must then join
  // the start's component (bounded retries; core/guards/hand_back.hpp).
  std::vector<Guard> dropped;
  for (int retry = 0; retry < kHandBackRounds && !roadmap.unreachable_guards.empty(); ++retry) {
    GuardOptions go = options.guards;
    go.seed = options.seed;
    go.stop = run.share(0.5, 1e-3);
    const auto joins = [&](const Vec3& p) { return joins_start(space, roadmap, p); };
    hand_back_surface(kernel, space, go, options.improve, roadmap.unreachable_guards, joins,
                      plan.guards, dropped);
    positions.clear();
    for (const auto& g : plan.guards.guards) positions.push_back(g.position);
    roadmap = build_roadmap(space, positions, plan.start, ro);
  }
  plan.roadmap = roadmap.stats;
  // Shortest paths use the roadmap's guard numbering; keep it until the tour is built.
  const ShortestPaths paths = compute_shortest_paths(roadmap);
  plan.timings.roadmap_ms = elapsed_ms(t);

  t = std::chrono::steady_clock::now();
  std::vector<std::size_t> order;
  if (paths.n > 1) {
    const DistanceMatrix d(paths.n, paths.distance);
    // Pairs without an exact leg hold upper bounds: the bound runs on the lower matrix.
    std::optional<DistanceMatrix> lower;
    if (!paths.exact) lower.emplace(paths.n, paths.lower);
    TourOptions to;
    to.bound_distances = lower ? &*lower : nullptr;
    to.closed = options.route.closed;
    to.start = 0;
    to.seed = options.seed;
    // What is left (at least 50 ms), at most the tour's own limit.
    to.stop = run.deadline_only().at_least(0.05).at_most(options.route.tour_time_limit_s);
    if (options.on_stage) options.on_stage("tour");
    const TourResult tour = solve_tour(d, to);
    plan.tour_stats = {tour.mst_preorder_length, tour.improved_length, tour.lower_bound};
    order = tour.order;
  } else {
    order = {0};
  }
  const InspectionPath path =
      build_inspection_path(space, roadmap, paths, order, options.route.closed);
  plan.timings.tour_ms = elapsed_ms(t);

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
  plan.unreachable_guards.insert(plan.unreachable_guards.begin(), dropped.begin(), dropped.end());
  plan.guards.finish(options.guards.coverage_target);
}

// --min-altitude: guards, roadmap samples, voxel links and the path's start all live in the
// workspace's free space, and path edges are straight segments between such points, so raising
// the workspace's floor to z = h keeps every one of them at z >= h.
Aabb raise_floor(Aabb workspace, double h) {
  if (!(h < workspace.max.z())) {
    throw ParameterError("min_altitude", std::to_string(h) +
                                             " m is at or above the workspace's top (z = " +
                                             std::to_string(workspace.max.z()) + ")");
  }
  workspace.min.z() = std::max(workspace.min.z(), h);
  return workspace;
}

// The plan-time bound's cost: the extra candidates' rays (a floor for tiny scenes) and the LP's
// rows (CLP's time grows with rows x columns; the most constraining rows are kept).
constexpr std::size_t kMinBoundRays = 20'000;
constexpr std::size_t kBoundLpRows = 1'000;

// The plan's guards (posed, with a camera) audited on independent samples; the planner's own
// caster and free space are reused.
PlanAudit audit_plan(const Mesh& mesh, const RayCaster& caster, const FreeSpace& space,
                     const PlanOptions& options, const Plan& plan) {
  const auto t = std::chrono::steady_clock::now();
  AuditOptions ao;
  ao.sensor = options.sensor;
  ao.samples = options.report.audit_samples;
  ao.seed = options.seed;
  ao.coverability_draws = 0;
  ao.views = options.guards.views;
  if (plan.camera) ao.fov_h_deg = plan.camera->fov_h_deg, ao.fov_v_deg = plan.camera->fov_v_deg;
  std::vector<AuditViewpoint> views;
  for (const auto& g : plan.guards.guards)
    views.push_back({g.position, plan.camera.has_value(), g.view.yaw_deg, g.view.pitch_deg});
  const AuditResult r = audit_coverage(mesh, caster, space, views, ao);
  return {r.coverage,    r.standard_error, r.samples,        r.rays,
          elapsed_ms(t), r.views_counted,  r.views_coverage, r.views_standard_error};
}

}  // namespace

namespace {

// Why no guard could see anything, by the likeliest cause first.
std::string nothing_reachable_warning(const Plan& plan) {
  const ReachableStats& fs = plan.free_space;
  std::string why =
      fs.reachable_voxels == 0
          ? "no free space: the robot can reach no position in the workspace (it lies inside "
            "the model or within {clearance} of it, or the openings to it are narrower than the "
            "free space resolves; check {workspace}, {start}, {clearance} and {voxel_size})"
          : "no free space sees the surface: every reachable position is out of {max_range} of "
            "it or outside its view (check {workspace} and {max_range})";
  return why + "; status no_free_space";
}

}  // namespace

double default_margin(const Mesh& mesh, const SensorConstraints& sensor) {
  return std::min(0.2 * mesh.bbox.diagonal(), sensor.max_range);
}

Plan plan_inspection(const Mesh& mesh, const PlanOptions& options,
                     const GuardProgressCallback& progress) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  // The time limit bounds the whole run: each stage gets a share of what is left.
  const StopCondition run = options.stop.start(t0);
  ThreadLimit limit(options.threads);
  Plan plan;
  plan.sensor = options.sensor;
  plan.camera = options.guards.camera;

  auto t = std::chrono::steady_clock::now();
  RayCaster caster(mesh);
  plan.timings.bvh_ms = elapsed_ms(t);

  t = std::chrono::steady_clock::now();
  std::string patch_warning;
  plan.patches = make_patches_within_budget(mesh, options.patches.patch_size,
                                            options.sensor.max_range, patch_warning);
  if (!patch_warning.empty()) plan.warnings.push_back(patch_warning);
  plan.timings.patches_ms = elapsed_ms(t);

  const FreeSpaceOptions& fs = options.free_space;
  const std::optional<Vec3>& start = options.route.start;
  plan.margin = fs.margin >= 0 ? fs.margin : default_margin(mesh, options.sensor);
  plan.workspace = fs.workspace ? *fs.workspace : mesh.bbox.grown(plan.margin);
  if (fs.min_altitude) plan.workspace = raise_floor(plan.workspace, *fs.min_altitude);
  plan.clearance = fs.clearance >= 0 ? fs.clearance : default_clearance(plan.patches.patch_size);
  // A start inside material (as the file winds it) would see only what facing turned inside
  // out; refused before the free space (two-sided inspection has no facing).
  if (start && !options.sensor.two_sided) refuse_start_in_material(mesh, *start);
  t = std::chrono::steady_clock::now();
  // A start in blocked space is the user's mistake: ReachableSpace says so (naming --start)
  // before the long guard stage.
  ReachableOptions ro =
      reachable_options(mesh, options.sensor, plan.clearance, plan.patches.patch_size);
  ro.voxel_size = fs.voxel_size;
  ro.memory_budget = fs.memory_budget;
  ro.start = start;
  ro.block_enclosed = !fs.enter_enclosed;
  // The stage stops at the run's deadline: a plan cannot place a guard before it is done.
  ro.stop = run.deadline_only();
  if (options.on_stage) options.on_stage("free space");
  const ReachableSpace reachable(mesh, plan.workspace, plan.clearance, ro);
  plan.free_space = reachable.stats();
  if (!reachable.warning().empty()) plan.warnings.push_back(reachable.warning());
  plan.start = reachable.start().value_or(start.value_or(mesh.bbox.min));
  std::optional<Mesh> turned;
  if (!plan.free_space.timed_out && !options.sensor.two_sided) {
    std::string flipped;
    turned = face_reachable_space(mesh, caster, plan.patches, reachable, flipped);
    if (turned) plan.warnings.push_back(flipped);
  }
  const Mesh& surface = turned ? *turned : mesh;
  const FreeSpace space(caster, mesh, plan.workspace, plan.clearance, &reachable);
  plan.timings.free_space_ms = elapsed_ms(t);
  const VisibilityKernel kernel(caster, plan.patches, options.sensor);
  if (plan.free_space.timed_out) {
    // Out of time before the free space was known: no guard (none could be verified), the
    // surface neither covered nor unreachable, status time_limit.
    plan.warnings.push_back(
        "free space: not finished within {time_limit}; no guard was placed (raise {time_limit}, "
        "or raise {voxel_size} for a coarser, faster grid)");
    plan.guards.covered.assign(plan.patches.count(), 0);
    plan.guards.unreachable.assign(plan.patches.count(), 0);
    finish_guards(kernel, false, plan.guards);
    plan.guards.status = CoverageStatus::TimeLimit;
    plan.timings.total_ms = elapsed_ms(t0);
    return plan;
  }

  t = std::chrono::steady_clock::now();
  if (options.on_stage) options.on_stage("guards");
  // The loop checks its limit between rounds and the final pass, roadmap and tour follow:
  // leave them a fifth of what is left.
  const StopCondition guard_stop = run.share(0.8, 1e-3);
  GuardOptions guard_options = options.guards;
  guard_options.seed = options.seed;
  guard_options.stop = guard_stop;
  if (plan.free_space.reachable_voxels == 0) {
    // The robot reaches no position, so no candidate can be valid: every patch is unreachable,
    // which is what either selector would find after testing each one (minutes on a large
    // model). Below, the result becomes no_free_space with its warning.
    plan.guards.covered.assign(plan.patches.count(), 0);
    plan.guards.unreachable.assign(plan.patches.count(), 1);
    finish_guards(kernel, false, plan.guards);
    plan.guards.status = CoverageStatus::Partial;
  } else if (options.selector.method == GuardMethod::Greedy) {
    GreedyOptions g;
    g.coverage_target = options.guards.coverage_target;
    g.pool_size = options.selector.greedy_pool;
    g.max_guards = options.guards.max_guards;
    g.stop = guard_stop;
    g.prune = options.improve.prune;
    plan.guards = select_guards_greedy(kernel, space, g);
  } else {
    plan.guards = select_guards(kernel, space, guard_options, options.improve, progress);
  }
  plan.timings.guards_ms = elapsed_ms(t);
  if (plan.guards.guards.empty() && plan.guards.status == CoverageStatus::Partial &&
      plan.guards.unreachable_measure >= plan.guards.total_measure) {
    plan.guards.status = CoverageStatus::NoFreeSpace;
    plan.warnings.push_back(nothing_reachable_warning(plan));
  }
  // A stopped run ends here: the caller asked to be done, not for the path, bound or audit.
  const bool stopped = plan.guards.status == CoverageStatus::Stopped;
  if (options.route.connect && !stopped) connect_guards(space, kernel, options, run, plan);
  if (options.guards.views.multiview()) {
    // Guards the path does not reach left the plan: the rule's coverage is counted again.
    tally_guard_views(plan.patches, options.guards.views, plan.guards);
    plan.guards.finish(options.guards.coverage_target, plan.guards.rule_fraction());
  }
  if (options.report.guard_bound && !stopped) {
    GuardBoundOptions bo;
    bo.seed = options.seed;
    // The bound's extra candidates cast at most a tenth of the guard loop's rays (and a floor
    // for tiny scenes), so it stays a small part of the plan's time; deterministic, unlike a
    // time budget.
    bo.ray_budget = std::max<std::size_t>(kMinBoundRays, plan.guards.rays / 10);
    bo.max_lp_rows = kBoundLpRows;
    bo.fractional.work =
        std::clamp<std::uint64_t>(static_cast<std::uint64_t>(ReportOptions::kBoundWorkPerRay *
                                                             static_cast<double>(plan.guards.rays)),
                                  ReportOptions::kMinBoundWork, ReportOptions::kMaxBoundWork);
    double bound_s =
        options.report.guard_bound_time_s >= 0.0 ? options.report.guard_bound_time_s : kInf;
    if (!run.never()) bound_s = std::min(bound_s, std::max(0.0, run.remaining_s()));
    bo.time_s = bound_s;
    plan.guard_bound = compute_guard_bound(surface, kernel, space, plan.guards, bo);
  }
  if (options.report.audit_samples > 0 && !stopped) {
    plan.audit = audit_plan(surface, caster, space, options, plan);
    const bool views = plan.audit.views_counted;
    const std::string gap = claim_beyond_audit(
        plan.guards.rule_fraction(), views ? plan.audit.views_coverage : plan.audit.coverage,
        views ? plan.audit.views_standard_error : plan.audit.standard_error, plan.audit.samples);
    if (!gap.empty()) plan.warnings.push_back(gap);
  }
  plan.timings.total_ms = elapsed_ms(t0);
  return plan;
}

}  // namespace sightline
