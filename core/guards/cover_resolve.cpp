#include "core/guards/cover_resolve.hpp"

#include <algorithm>
#include <chrono>

#include "core/guards/area_pick.hpp"
#include "core/guards/guard_selection.hpp"
#include "core/guards/set_cover.hpp"
#include "core/guards/surface_workspace.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"

namespace sightline {

std::vector<ScoredCandidate> draw_pool(const VisibilityKernel& kernel, const FreeSpace& space,
                                       std::span<const std::uint8_t> unreachable, std::size_t count,
                                       std::uint64_t seed, std::uint32_t first) {
  const auto& patches = kernel.patches().patches;
  AreaPick by_area;
  for (std::size_t i = 0; i < patches.size(); ++i)
    by_area.add(unreachable[i] ? 0.0 : patches[i].area);
  std::vector<Vec3> drawn(count);
  std::vector<std::uint8_t> ok(count, 0);
  if (by_area.total() > 0.0) {
    parallel_for(count, [&](std::size_t i) {
      Rng rng = Rng::for_item(seed, 0x9001'5ee5ull, i);
      for (int attempt = 0; attempt < 8 && !ok[i]; ++attempt) {
        const auto id = static_cast<std::uint32_t>(by_area.pick(rng));
        ok[i] = draw_candidate(kernel, space, id, CandidateSampling::RayShooting, rng, drawn[i]);
      }
    });
  }
  std::vector<ScoredCandidate> pool;
  for (std::size_t i = 0; i < count; ++i)
    if (ok[i]) pool.push_back({drawn[i], first + static_cast<std::uint32_t>(i), 1.0});
  return pool;
}

ResolveStats resolve_cover(const VisibilityKernel& kernel, std::span<const ScoredCandidate> scored,
                           const ResolveOptions& options, GuardResult& result) {
  const auto t0 = std::chrono::steady_clock::now();
  ResolveStats st;
  st.before = result.guards.size();
  // Per round, the best-scored candidates that are not that round's winner (a candidate at a
  // guard's exact position is the winner; the guards are in the pool already).
  std::vector<Vec3> kept;
  std::vector<std::size_t> round_ids;
  auto is_guard = [&](const Vec3& p) {
    return std::any_of(result.guards.begin(), result.guards.end(),
                       [&](const Guard& g) { return g.position == p; });
  };
  for (std::size_t b = 0; b < scored.size();) {
    std::size_t e = b;
    while (e < scored.size() && scored[e].round == scored[b].round) ++e;
    round_ids.clear();
    for (std::size_t c = b; c < e; ++c)
      if (scored[c].score > 0.0) round_ids.push_back(c);
    std::stable_sort(round_ids.begin(), round_ids.end(), [&](std::size_t x, std::size_t y) {
      return scored[x].score > scored[y].score;
    });
    std::size_t taken = 0;
    for (std::size_t c : round_ids) {
      if (taken >= options.per_round) break;
      if (is_guard(scored[c].position)) continue;
      kept.push_back(scored[c].position);
      ++taken;
    }
    b = e;
  }
  auto sets = kernel.visible_from_each(kept, nullptr, &st.rays);
  for (const auto& g : result.guards) sets.push_back(g.seen);  // the fallback is in the pool
  st.pool = sets.size();

  const auto& patches = kernel.patches().patches;
  const std::size_t n = patches.size();
  std::vector<double> area(n);
  for (std::size_t i = 0; i < n; ++i) area[i] = patches[i].area;
  // The loop's own stopping rule: the target share of the area not given up as unreachable
  // (and no less than one patch of it, so a target of 1 is met exactly).
  const double reachable = result.total_measure - result.unreachable_measure;
  const double stop =
      std::min(target_measure(options.coverage_target, reachable), result.covered_measure);
  const SetCoverResult cover = greedy_irredundant_cover(sets, area, stop);
  const std::vector<std::size_t>& final_sets = cover.chosen;
  st.after = final_sets.size();
  if (cover.covered >= stop && st.after < st.before) {
    st.used = true;
    const std::size_t guards_from = kept.size();
    std::vector<Guard> guards;
    for (std::size_t j : final_sets) {
      Guard g;
      if (j < guards_from) {
        g.position = kept[j];
        g.seen = std::move(sets[j]);
      } else {
        g = result.guards[j - guards_from];
      }
      guards.push_back(std::move(g));
    }
    result.guards = std::move(guards);
    result.unreachable_measure = tally_coverage(
        result.guards, n, [&](std::uint32_t id) { return area[id]; }, &Guard::new_area,
        &Guard::seen_area, result.covered, result.covered_measure, result.unreachable);
  }
  st.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

}  // namespace sightline
