#include "core/guards/guard_merge.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <numeric>

#include "core/guards/area_pick.hpp"
#include "core/guards/covering_loop.hpp"
#include "core/guards/guard_selection.hpp"
#include "core/guards/surface_workspace.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"

namespace sightline {
namespace {

constexpr std::uint64_t kMergePurpose = 0x6d65'7267'6521ull;

// The state of the search: how many live guards see each patch, and the area that may still
// be given up above the target.
struct Cover {
  std::vector<std::uint32_t> count;
  std::vector<std::uint8_t> alive;
  double covered = 0.0;
  double stop = 0.0;  // coverage may not fall below this
  double slack() const { return std::max(0.0, covered - stop); }
};

// Patches that only the guards a and b (b may equal a) see: lost if both went.
std::vector<std::uint32_t> lost_without(const Cover& cover, const std::vector<std::uint32_t>& a,
                                        const std::vector<std::uint32_t>& b, bool pair) {
  std::vector<std::uint32_t> out;
  if (!pair) {
    for (auto id : a)
      if (cover.count[id] == 1) out.push_back(id);
    return out;
  }
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a[i] < b[j])) {
      if (cover.count[a[i]] == 1) out.push_back(a[i]);
      ++i;
    } else if (i == a.size() || b[j] < a[i]) {
      if (cover.count[b[j]] == 1) out.push_back(b[j]);
      ++j;
    } else {
      if (cover.count[a[i]] == 2) out.push_back(a[i]);
      ++i, ++j;
    }
  }
  return out;
}

// Area of `ids` that v does not see, stopping once it exceeds `allowed` (then it returns
// more than `allowed`). Range and incidence first (no rays), then occlusion.
double missed_area(const VisibilityKernel& kernel, const Vec3& v,
                   std::span<const std::uint32_t> ids, std::span<const double> area, double allowed,
                   std::size_t& rays) {
  const auto& caster = kernel.caster();
  double missed = 0.0;
  std::vector<std::uint32_t> cast;
  cast.reserve(ids.size());
  for (auto id : ids) {
    if (kernel.within_constraints(id, v)) {
      cast.push_back(id);
    } else if ((missed += area[id]) > allowed) {
      return missed;
    }
  }
  for (auto id : cast) {
    const Segment s = kernel.sight_line(id, v);
    ++rays;
    if (caster.occluded(s.from, s.to) && (missed += area[id]) > allowed) return missed;
  }
  return missed;
}

}  // namespace

MergeStats merge_guards(const VisibilityKernel& kernel, const FreeSpace& space,
                        const MergeOptions& options, GuardResult& result) {
  const auto t0 = std::chrono::steady_clock::now();
  MergeStats st;
  st.before = result.guards.size();
  const auto& patches = kernel.patches().patches;
  const std::size_t n = patches.size();
  std::vector<double> area(n);
  for (std::size_t i = 0; i < n; ++i) area[i] = patches[i].area;

  auto& guards = result.guards;
  Cover cover;
  cover.count.assign(n, 0);
  cover.alive.assign(guards.size(), 1);
  for (const auto& g : guards)
    for (auto id : g.seen) ++cover.count[id];
  cover.covered = result.covered_area;
  const double reachable = result.total_area - result.unreachable_area;
  cover.stop = std::min(options.coverage_target * reachable * (1 + 1e-12), result.covered_area);

  auto unique_area = [&](std::size_t g) {
    double a = 0.0;
    for (auto id : guards[g].seen)
      if (cover.count[id] == 1) a += area[id];
    return a;
  };
  auto remove = [&](std::size_t g) {
    cover.alive[g] = 0;
    for (auto id : guards[g].seen)
      if (--cover.count[id] == 0) cover.covered -= area[id];
  };
  auto over_budget = [&] { return options.ray_budget > 0 && st.rays >= options.ray_budget; };

  const double range = kernel.constraints().max_range;
  std::vector<double> missed(options.draws_per_pair);
  std::vector<Vec3> drawn(options.draws_per_pair);
  std::vector<std::uint8_t> ok(options.draws_per_pair);
  std::vector<std::size_t> rays(options.draws_per_pair);
  std::uint64_t pair_key = 0;  // numbers the pairs tried, in order: keys the draw streams
  for (std::size_t pass = 0; pass < options.max_passes && !over_budget(); ++pass) {
    bool changed = false;
    // Guards that hold least on their own first: the likeliest to go.
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t g = 0; g < guards.size(); ++g)
      if (cover.alive[g]) order.emplace_back(unique_area(g), g);
    std::stable_sort(order.begin(), order.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    for (const auto& [ignored, g] : order) {
      if (!cover.alive[g] || over_budget()) continue;
      // What g alone holds may simply be given up.
      const double alone = unique_area(g);
      if (alone <= cover.slack()) {
        remove(g);
        ++st.dropped;
        changed = true;
        continue;
      }
      // The nearest live guards (ties to the lower index); beyond twice the range no single
      // viewpoint sees both guards' patches.
      std::vector<std::pair<double, std::size_t>> near;
      for (std::size_t h = 0; h < guards.size(); ++h) {
        if (h == g || !cover.alive[h]) continue;
        const double d = (guards[h].position - guards[g].position).norm();
        if (d <= 2.0 * range) near.emplace_back(d, h);
      }
      std::sort(near.begin(), near.end());
      if (near.size() > options.neighbours) near.resize(options.neighbours);
      for (const auto& [distance, h] : near) {
        if (over_budget()) break;
        const auto lost = lost_without(cover, guards[g].seen, guards[h].seen, true);
        if (lost.empty()) continue;  // both redundant together: pruning's job
        AreaPick by_area;
        for (auto id : lost) by_area.add(area[id]);
        const double allowed = cover.slack();
        ++st.pairs;
        const std::uint64_t key = pair_key++;
        // Each draw sees one lost patch (chosen by area) by construction; it must see the rest
        // but for the slack.
        parallel_for(options.draws_per_pair, [&](std::size_t i) {
          Rng rng = Rng::for_item(hash_combine(options.seed, kMergePurpose), key, i);
          const std::size_t k = by_area.pick(rng);
          rays[i] = 1;
          ok[i] =
              draw_candidate(kernel, space, lost[k], CandidateSampling::RayShooting, rng, drawn[i]);
          missed[i] = ok[i] ? missed_area(kernel, drawn[i], lost, area, allowed, rays[i]) : kInf;
        });
        std::size_t best = options.draws_per_pair;
        for (std::size_t i = 0; i < options.draws_per_pair; ++i) {
          st.rays += rays[i];
          if (ok[i] && missed[i] <= allowed &&
              (best == options.draws_per_pair || missed[i] < missed[best]))
            best = i;
        }
        if (best == options.draws_per_pair) continue;
        Guard merged;
        merged.position = drawn[best];
        kernel.visible_from(merged.position, merged.seen, nullptr, &st.rays);
        for (auto id : merged.seen)
          if (cover.count[id]++ == 0) cover.covered += area[id];
        remove(g);
        remove(h);
        guards.push_back(std::move(merged));
        cover.alive.push_back(1);
        ++st.merges;
        changed = true;
        break;
      }
    }
    if (!changed) break;
  }
  st.budget_hit = over_budget();

  if (st.merges + st.dropped > 0) {
    // Live guards in their order, the merged viewpoints after them.
    std::vector<Guard> kept;
    for (std::size_t g = 0; g < guards.size(); ++g)
      if (cover.alive[g]) kept.push_back(std::move(guards[g]));
    guards = std::move(kept);
    std::vector<double> seen_area(guards.size(), 0.0);
    for (std::size_t g = 0; g < guards.size(); ++g)
      for (auto id : guards[g].seen) seen_area[g] += area[id];
    const auto keep = redundant_guard_filter(
        guards.size(), n, [&](std::size_t g) -> const auto& { return guards[g].seen; },
        [&](std::size_t g) { return seen_area[g]; });
    result.pruned += keep_flagged(guards, keep);
    result.unreachable_area = tally_coverage(
        guards, n, [&](std::uint32_t id) { return area[id]; }, &Guard::new_area, &Guard::seen_area,
        result.covered, result.covered_area, result.unreachable);
  }
  st.after = guards.size();
  st.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

}  // namespace sightline
