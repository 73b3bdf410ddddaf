#include "core/guards/view_prune.hpp"

#include <algorithm>
#include <numeric>

#include "core/guards/guard_selection.hpp"

namespace sightline {

ViewPruneStats prune_view_guards(const PatchSet& set, const MultiViewRule& given,
                                 std::vector<Guard>& guards, double keep_area, bool prune,
                                 bool slack) {
  ViewPruneStats stats;
  MultiViewRule rule = given;
  rule.prepare();
  const auto& patches = set.patches;
  const std::size_t n = patches.size();
  // Per patch: the (guard, direction) views still kept and the good pairs among them.
  struct View {
    std::uint32_t guard;
    Vec3 dir;
  };
  std::vector<std::vector<View>> views(n);
  for (std::size_t g = 0; g < guards.size(); ++g) {
    for (auto id : guards[g].seen) {
      const Vec3 d = guards[g].position - patches[id].centre;
      const double len = d.norm();
      views[id].push_back({static_cast<std::uint32_t>(g), len > 0 ? Vec3(d / len) : Vec3::UnitZ()});
    }
  }
  std::vector<std::uint32_t> pairs(n, 0);
  if (rule.multiview()) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t a = 0; a < views[i].size(); ++a)
        for (std::size_t b = a + 1; b < views[i].size(); ++b)
          if (rule.pair_ok(views[i][a].dir, views[i][b].dir)) ++pairs[i];
  }
  auto meets = [&](std::size_t count, std::uint32_t pair_count) {
    return count >= rule.views && (!rule.multiview() || pair_count > 0);
  };
  // The good pairs patch i's view from guard g takes part in, and that view's slot.
  auto pairs_with = [&](std::size_t i, std::uint32_t g, std::size_t& slot) {
    slot = views[i].size();
    for (std::size_t a = 0; a < views[i].size(); ++a)
      if (views[i][a].guard == g) slot = a;
    std::uint32_t c = 0;
    if (!rule.multiview()) return c;
    for (std::size_t a = 0; a < views[i].size(); ++a)
      if (a != slot && rule.pair_ok(views[i][a].dir, views[i][slot].dir)) ++c;
    return c;
  };
  double met_area = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (meets(views[i].size(), pairs[i])) met_area += patches[i].area;

  std::vector<std::size_t> order(guards.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return guards[a].new_area < guards[b].new_area;
  });
  std::vector<std::uint8_t> keep(guards.size(), 1);
  auto loss_of = [&](std::uint32_t g) {
    double loss = 0.0;
    for (auto id : guards[g].seen) {
      std::size_t slot;
      const std::uint32_t with = pairs_with(id, g, slot);
      if (meets(views[id].size(), pairs[id]) && !meets(views[id].size() - 1, pairs[id] - with))
        loss += patches[id].area;
    }
    return loss;
  };
  auto remove = [&](std::uint32_t g, double loss) {
    for (auto id : guards[g].seen) {
      std::size_t slot;
      pairs[id] -= pairs_with(id, g, slot);
      views[id].erase(views[id].begin() + static_cast<std::ptrdiff_t>(slot));
    }
    met_area -= loss;
    keep[g] = 0;
  };
  if (prune && guards.size() > 1) {
    for (std::size_t g : order) {
      const double loss = loss_of(static_cast<std::uint32_t>(g));
      if (loss > 0.0) continue;
      remove(static_cast<std::uint32_t>(g), loss);
      ++stats.pruned;
    }
  }
  if (slack && keep_area > 0.0) {
    for (std::size_t g : order) {
      if (!keep[g]) continue;
      if (std::count(keep.begin(), keep.end(), 1) <= 1) break;
      const double loss = loss_of(static_cast<std::uint32_t>(g));
      if (met_area - loss < keep_area) continue;
      remove(static_cast<std::uint32_t>(g), loss);
      ++stats.dropped;
    }
  }
  std::vector<Guard> kept;
  for (std::size_t g = 0; g < guards.size(); ++g)
    if (keep[g]) kept.push_back(std::move(guards[g]));
  guards = std::move(kept);
  return stats;
}

}  // namespace sightline
