#include "core/guards/guard_bound.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>

#include "core/guards/cover_lp.hpp"
#include "core/guards/surface_workspace.hpp"
#include "core/guards/witness_bound.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"

namespace sightline {
namespace {
constexpr std::uint64_t kBoundPurpose = 0xb0d;
}

GuardBound compute_guard_bound(const Mesh& mesh, const VisibilityKernel& kernel, const FreeSpace& space,
                               const GuardResult& result, const GuardBoundOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  GuardBound b;
  const PatchSet& patches = kernel.patches();
  const std::size_t n = patches.count();
  std::vector<std::uint32_t> covered;
  for (std::size_t i = 0; i < n && i < result.covered.size(); ++i)
    if (result.covered[i]) covered.push_back(static_cast<std::uint32_t>(i));
  if (covered.empty()) {
    b.method = "none";
    return b;
  }
  // The pool: the plan's guards (their visible sets are known), then candidates drawn for
  // evenly spread covered patches, taken in draw order while their rays fit the budget.
  std::vector<std::vector<std::uint32_t>> sets;
  for (const auto& g : result.guards) sets.push_back(g.seen);
  const std::size_t targets = std::min(options.pool_patches, covered.size());
  const std::size_t m = targets * options.draws_per_patch;
  constexpr std::size_t kBatch = 32;  // culled sets held at once
  std::size_t budget = options.ray_budget;
  std::vector<Vec3> drawn(kBatch);
  std::vector<std::uint8_t> ok(kBatch);
  std::vector<std::vector<std::uint32_t>> culled(kBatch), seen(kBatch);
  for (std::size_t first = 0; first < m && budget > 0; first += kBatch) {
    const std::size_t count = std::min(m, first + kBatch) - first;
    parallel_for(count, [&](std::size_t i) {
      const std::size_t k = first + i;
      const std::uint32_t p = covered[(k / options.draws_per_patch) * covered.size() / targets];
      Rng rng = Rng::for_item(options.seed, kBoundPurpose, k);
      ok[i] = draw_candidate(kernel, space, p, CandidateSampling::RayShooting, rng, drawn[i]);
      culled[i].clear();
      if (ok[i]) kernel.candidates_from(drawn[i], culled[i]);
    });
    std::size_t take = 0;  // the prefix of this batch that fits
    for (; take < count; ++take) {
      if (!ok[take]) continue;
      if (culled[take].size() > budget) break;
      budget -= culled[take].size();
      b.rays += culled[take].size();
    }
    parallel_for(take, [&](std::size_t i) {
      if (ok[i]) kernel.unoccluded_from(drawn[i], culled[i], seen[i]);
    });
    for (std::size_t i = 0; i < take; ++i)
      if (ok[i]) sets.push_back(std::move(seen[i]));
    if (take < count) break;
  }
  b.pool = sets.size();

  const CoverLp lp = solve_cover_lp(sets, result.covered, options.max_lp_rows);
  b.pool_lp_solved = lp.solved;
  b.pool_lp_value = lp.value;
  b.pool_lp = cover_lp_bound(lp);

  // Witness candidates: covered patches seen by the fewest pool members first (small view
  // regions: corners, pits, slot bottoms), ties by id.
  std::vector<std::uint32_t> seen_by(n, 0);
  for (const auto& s : sets)
    for (auto id : s) ++seen_by[id];
  std::vector<std::uint32_t> order = covered;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t x, std::uint32_t y) { return seen_by[x] < seen_by[y]; });
  const auto by_view = witness_set(mesh, patches, kernel.constraints(), space.workspace(), order);
  // Occlusion does not enter the certificate, so also try patches spread evenly over the
  // surface (ids follow a Morton curve): the larger set is kept, both are valid.
  std::vector<std::uint32_t> spread;
  const std::size_t stride = std::max<std::size_t>(1, covered.size() / WitnessOptions{}.max_tested);
  for (std::size_t k = 0; k < covered.size(); k += stride) spread.push_back(covered[k]);
  const auto by_place = witness_set(mesh, patches, kernel.constraints(), space.workspace(), spread);
  b.witness = std::max(by_view.size(), by_place.size());

  if (options.fractional_bound) {
    // Weight candidates: the disjoint witnesses (their weights 1 are feasible), then patches
    // spread evenly over the covered surface, then those few pool members see.
    const auto t1 = std::chrono::steady_clock::now();
    std::vector<std::uint32_t> candidates = by_view.size() >= by_place.size() ? by_view : by_place;
    const std::size_t room = options.fractional.max_witnesses > candidates.size()
                                 ? options.fractional.max_witnesses - candidates.size()
                                 : 0;
    const std::size_t step =
        std::max<std::size_t>(1, covered.size() / std::max<std::size_t>(1, room));
    for (std::size_t k = 0; k < covered.size(); k += step) candidates.push_back(covered[k]);
    candidates.insert(candidates.end(), order.begin(), order.end());
    FractionalWitnessOptions fo = options.fractional;
    fo.seed = hash_combine(options.seed, kBoundPurpose);
    const double spent_s = std::chrono::duration<double>(t1 - t0).count();
    fo.time_s = std::min(fo.time_s, std::max(0.0, options.time_s - spent_s));
    b.fractional =
        fractional_witness_bound(patches, candidates, kernel.constraints(), space.workspace(), fo);
    b.fractional_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  }

  b.lower = std::max(b.witness, b.fractional.bound);
  b.method = b.fractional.bound > b.witness ? "fractional_witness" : "witness";
  b.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return b;
}

}  // namespace sightline
