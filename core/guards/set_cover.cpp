#include "core/guards/set_cover.hpp"

#include <queue>

#include "core/guards/covering_loop.hpp"

namespace sightline {

SetCoverResult greedy_set_cover(std::span<const std::vector<std::uint32_t>> sets,
                                std::span<const double> measure, double stop_at,
                                const std::function<bool(std::size_t)>& keep_going) {
  SetCoverResult out;
  std::vector<std::uint8_t> covered(measure.size(), 0);
  auto gain = [&](std::size_t c) {
    double a = 0.0;
    for (auto id : sets[c])
      if (!covered[id]) a += measure[id];
    return a;
  };
  using Entry = std::pair<double, std::size_t>;
  auto cmp = [](const Entry& a, const Entry& b) {
    return a.first < b.first || (a.first == b.first && a.second > b.second);
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(cmp)> heap(cmp);
  for (std::size_t c = 0; c < sets.size(); ++c) heap.push({gain(c), c});
  while (!heap.empty() && out.covered < stop_at) {
    if (keep_going && !keep_going(out.chosen.size())) {
      out.stopped = true;
      break;
    }
    const std::size_t c = heap.top().second;
    heap.pop();
    const double exact = gain(c);
    if (exact <= 0.0) continue;
    if (!heap.empty() && exact < heap.top().first) {
      heap.push({exact, c});
      continue;
    }
    for (auto id : sets[c]) covered[id] = 1;
    out.covered += exact;
    out.chosen.push_back(c);
    out.gain.push_back(exact);
  }
  return out;
}

SetCoverResult greedy_irredundant_cover(std::span<const std::vector<std::uint32_t>> sets,
                                        std::span<const double> measure, double stop_at) {
  const SetCoverResult greedy = greedy_set_cover(sets, measure, stop_at);
  const auto keep = redundant_guard_filter(
      greedy.chosen.size(),
      measure.size(), [&](std::size_t c) -> const auto& { return sets[greedy.chosen[c]]; },
      [&](std::size_t c) { return greedy.gain[c]; });
  SetCoverResult out;
  out.covered = greedy.covered;  // pruning drops only sets whose every element stays covered
  for (std::size_t c = 0; c < greedy.chosen.size(); ++c) {
    if (!keep[c]) continue;
    out.chosen.push_back(greedy.chosen[c]);
    out.gain.push_back(greedy.gain[c]);
  }
  return out;
}

}  // namespace sightline
