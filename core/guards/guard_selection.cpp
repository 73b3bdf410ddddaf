#include "core/guards/guard_selection.hpp"

#include <algorithm>
#include <chrono>

#include "core/guards/unreachable_patches.hpp"

namespace sightline {

// Coverage, seen and new areas from the guards' visible sets; unreachable patches that some
// guard sees are cleared.
static void recompute_coverage(const PatchSet& set, GuardResult& result) {
  const auto& patches = set.patches;
  result.tally(
      patches.size(), [&](std::uint32_t id) { return patches[id].area; }, set.total_area);
}

void finish_guards(const VisibilityKernel& kernel, bool prune, GuardResult& result,
                   const CameraModel* camera) {
  const auto& patches = kernel.patches().patches;
  const std::size_t n = patches.size();
  {
    std::vector<Vec3> positions;
    std::vector<Frustum> views;
    for (const auto& g : result.guards) {
      positions.push_back(g.position);
      if (camera) views.emplace_back(Pose{g.position, g.view}, *camera);
    }
    auto sets = kernel.visible_from_each(positions, nullptr, nullptr, views);
    for (std::size_t g = 0; g < sets.size(); ++g) result.guards[g].seen = std::move(sets[g]);
  }
  if (prune) {
    const auto keep = redundant_guard_filter(
        result.guards.size(),
        n, [&](std::size_t g) -> const auto& { return result.guards[g].seen; },
        [&](std::size_t g) { return result.guards[g].new_area; });
    result.pruned += keep_flagged(result.guards, keep);
  }

  recompute_coverage(kernel.patches(), result);
}

std::vector<Guard> drop_guards(const PatchSet& patches, std::span<const std::uint32_t> indices,
                               GuardResult& result) {
  // The kept guards' visible sets are still known: re-tally them, then what was covered and is
  // no longer is what only the removed guards saw.
  return result.drop(indices, [&](const std::vector<Guard>&) {
    const std::vector<std::uint8_t> was_covered = result.covered;
    recompute_coverage(patches, result);
    for (std::size_t i = 0; i < was_covered.size(); ++i) {
      if (was_covered[i] && !result.covered[i]) {
        result.unreachable[i] = 1;
        result.unreachable_measure += patches.patches[i].area;
      }
    }
  });
}

void tally_guard_views(const PatchSet& set, const MultiViewRule& rule, GuardResult& result) {
  std::vector<Vec3> centres, positions;
  std::vector<double> area;
  for (const auto& p : set.patches) {
    centres.push_back(p.centre);
    area.push_back(p.area);
  }
  std::vector<std::span<const std::uint32_t>> seen;
  for (const auto& g : result.guards) {
    positions.push_back(g.position);
    seen.emplace_back(g.seen);
  }
  result.views = tally_views(rule, centres, area, positions, seen);
}

namespace {

// The loop's guards (poses with a camera) and counters as a result, before finish_guards. Moves
// the unreachable marks out of `loop`.
GuardResult result_of(const VisibilityKernel& kernel, CoveringOutcome<Pose>& loop,
                      const CameraModel* camera) {
  GuardResult result;
  result.total_measure = kernel.patches().total_area;
  result.unreachable = std::move(loop.unreachable);
  result.status = loop.status;
  result.rounds = loop.rounds;
  result.draws = loop.draws;
  result.candidates_scored = loop.counters.candidates_scored;
  result.rays = loop.counters.tests;
  for (std::size_t g = 0; g < loop.guards.size(); ++g) {
    Guard guard;
    guard.position = loop.guards[g].position;
    if (camera) guard.view = loop.guards[g].view;
    guard.new_area = loop.new_measure[g];
    result.guards.push_back(std::move(guard));
  }
  return result;
}

// K >= 2 views per point: the multi-view loop, full visible sets, the multi-view pruning and
// drop into the slack, and the tally. `o` carries the classified unreachable patches and the
// loop's share of the time limit.
GuardResult select_multiview_guards(const VisibilityKernel& kernel, const FreeSpace& space,
                                    const SurfaceWorkspace& ws, const GuardOptions& options,
                                    const ImproveOptions& improve, const GuardOptions& o,
                                    const std::vector<Pose>& pool,
                                    const GuardProgressCallback& progress) {
  const CameraModel* camera = options.camera ? &*options.camera : nullptr;
  const auto& patches = kernel.patches().patches;
  std::vector<Vec3> centres;
  for (const auto& p : patches) centres.push_back(p.centre);
  auto loop =
      run_covering_loop(ws, o, progress, MultiViewDemand(options.views, centres, o.prior_views));
  GuardResult result = result_of(kernel, loop, camera);
  for (std::size_t i = 0; i < loop.given_up.size(); ++i)
    if (loop.given_up[i]) result.given_up_area += patches[i].area;
  const CoverageStatus stop = result.status;
  finish_guards(kernel, false, result, camera);
  // Pruning tries the guards that met least demand first (finish_guards counted single views).
  for (std::size_t g = 0; g < result.guards.size(); ++g)
    result.guards[g].new_area = loop.new_measure[g];
  // The new guards' tally: the slack drop keeps at least the target's share of it.
  tally_guard_views(kernel.patches(), options.views, result);
  double excluded = result.given_up_area;
  for (std::size_t i = 0; i < result.unreachable.size(); ++i)
    if (result.unreachable[i]) excluded += patches[i].area;
  const double keep =
      std::min(result.views.met_area,
               target_measure(options.coverage_target, result.total_measure - excluded));
  const bool slack = improve.merge && stop == CoverageStatus::Complete && o.prior_views.empty();
  result.view_prune = prune_view_guards(kernel.patches(), options.views, result.guards, keep,
                                        improve.prune && o.prior_views.empty(), slack);
  result.pruned = result.view_prune.pruned;
  if (slack && !pool.empty()) {
    // Greedy multicover over every candidate the loop drew (the loop's guards among them).
    const auto t0 = std::chrono::steady_clock::now();
    MulticoverStats& ms = result.multicover;
    ms.pool = pool.size();
    ms.loop_guards = result.guards.size();
    std::vector<Vec3> positions;
    std::vector<Frustum> views;
    for (const Pose& p : pool) {
      positions.push_back(p.position);
      if (camera) views.emplace_back(p, *camera);
    }
    auto sets = kernel.visible_from_each(positions, nullptr, &ms.rays, views);
    const MulticoverChoice choice =
        greedy_multicover(kernel.patches(), options.views, positions, sets, keep);
    std::vector<Guard> alt;
    for (std::size_t i = 0; i < choice.chosen.size(); ++i) {
      Guard g;
      g.position = pool[choice.chosen[i]].position;
      if (camera) g.view = pool[choice.chosen[i]].view;
      g.new_area = choice.gain[i];
      g.seen = sets[choice.chosen[i]];
      alt.push_back(std::move(g));
    }
    const ViewPruneStats alt_prune =
        prune_view_guards(kernel.patches(), options.views, alt, keep, improve.prune, true);
    ms.greedy_guards = alt.size();
    if (choice.met_area >= keep && alt.size() < result.guards.size()) {
      result.guards = std::move(alt);
      result.view_prune = alt_prune;
      result.pruned = alt_prune.pruned;
      ms.used = true;
    }
    result.rays += ms.rays;
    ms.ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    // Local search over the same pool and fresh draws; its last drops are the pruning again.
    std::vector<PoolView> searched;
    for (std::size_t i = 0; i < pool.size(); ++i) searched.push_back({pool[i], std::move(sets[i])});
    ViewMergeOptions vo;
    vo.seed = options.seed;
    vo.stop = options.stop.deadline_only();  // as the single-view merge's
    // Fresh draws get half the rays of the loop and the pool's visible sets (at least 250k);
    // the pool's viewpoints cost none (benchmarks/RESULTS.md, "Photogrammetry coverage").
    vo.ray_budget = std::max<std::size_t>(result.rays / 2, 250'000);
    result.view_merge = merge_view_guards(kernel, space, camera, options.views, keep,
                                          result.unreachable, options.coverage_target * (1 - 1e-12),
                                          std::move(searched), vo, result.guards);
    result.rays += result.view_merge.rays;
  }
  recompute_coverage(kernel.patches(), result);
  tally_guard_views(kernel.patches(), options.views, result);
  result.finish(options.coverage_target, result.rule_fraction());
  return result;
}

}  // namespace

GuardResult select_guards(const VisibilityKernel& kernel, const FreeSpace& space,
                          const GuardOptions& options, const ImproveOptions& improve,
                          const GuardProgressCallback& progress) {
  const CameraModel* camera = options.camera ? &*options.camera : nullptr;
  SurfaceWorkspace ws(kernel, space, options.sampling, options.scoring, options.seed, camera);
  GuardOptions o = options;
  if (o.classify_unreachable && space.reachable() && o.known_unreachable.empty()) {
    // The pass counts against the time limit: at most half of it, the loop gets the rest (at
    // least a millisecond, so it still runs a round).
    o.known_unreachable =
        classify_unreachable_patches(kernel, space, o.seed, 64, o.stop.share(0.5));
    o.stop = o.stop.at_least(1e-3);
  }
  if (options.views.multiview()) {
    std::vector<Pose> pool;
    if (improve.merge && o.prior_views.empty()) ws.record_pool(&pool);
    return select_multiview_guards(kernel, space, ws, options, improve, o, pool, progress);
  }
  std::vector<ScoredCandidate> scored;
  const bool resolve = (improve.resolve || improve.resolve_pool > 0) && !camera;
  if (resolve) ws.record_scores(&scored);
  if (options.accept) ws.accept_only(options.accept);
  auto loop = run_covering_loop(ws, o, progress);
  GuardResult result = result_of(kernel, loop, camera);
  const CoverageStatus stop = result.status;
  finish_guards(kernel, improve.prune, result, camera);
  if (resolve && stop != CoverageStatus::Stopped) {
    ResolveOptions ro;
    ro.per_round = improve.resolve_per_round;
    ro.coverage_target = options.coverage_target;
    if (improve.resolve_pool > 0 && !options.accept) {
      // Rounds after the loop's, so each sampled viewpoint is its own "round" of one.
      const std::uint32_t first = scored.empty() ? 0 : scored.back().round + 1;
      auto pool =
          draw_pool(kernel, space, result.unreachable, improve.resolve_pool, options.seed, first);
      scored.insert(scored.end(), pool.begin(), pool.end());
    }
    result.resolve = resolve_cover(kernel, scored, ro, result);
  }
  // Local search after the loop (not after a time limit: the user's clock has run out; not for
  // a restricted re-run such as the hand-back's, whose draws must pass `accept`).
  if (improve.merge && !camera && !options.accept && stop == CoverageStatus::Complete &&
      result.guards.size() > 1) {
    MergeOptions mo;
    mo.coverage_target = options.coverage_target;
    mo.seed = options.seed;
    // One and a half times the loop's rays again, and at least 250k rays (about 0.1 s here):
    // where the loop is cheap next to the rest of the plan (free space) a small budget left
    // guards the merge would remove; where the loop is most of the plan (the plant) this keeps
    // the plan near 1.5x the loop's time (benchmarks/RESULTS.md, "Guard count"). Small
    // scenes finish below it.
    mo.ray_budget = std::max<std::size_t>(3 * result.rays / 2, 250'000);
    // The loop met the target within the time limit; what is left of it bounds the step too.
    mo.stop = options.stop.deadline_only();
    result.merge = merge_guards(kernel, space, mo, result);
    result.rays += result.merge.rays;
  }
  result.finish(options.coverage_target);
  return result;
}

}  // namespace sightline
