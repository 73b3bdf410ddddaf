#include "core/guards/greedy_multicover.hpp"

#include <queue>

namespace sightline {

MulticoverChoice greedy_multicover(const PatchSet& set, const MultiViewRule& rule,
                                   std::span<const Vec3> positions,
                                   std::span<const std::vector<std::uint32_t>> seen,
                                   double target_area) {
  const auto& patches = set.patches;
  std::vector<Vec3> centres;
  centres.reserve(patches.size());
  for (const auto& p : patches) centres.push_back(p.centre);
  ViewDemand demand(rule, centres);
  const double units = static_cast<double>(rule.units());
  auto gain_of = [&](std::size_t c) {
    double g = 0.0;
    for (auto id : seen[c])
      g += patches[id].area * static_cast<double>(demand.gain(id, positions[c]));
    return g / units;
  };
  struct Entry {
    double gain;
    std::size_t index;
    bool operator<(const Entry& o) const {  // max-heap on gain, ties to the lower index
      return gain < o.gain || (gain == o.gain && index > o.index);
    }
  };
  std::priority_queue<Entry> heap;
  for (std::size_t c = 0; c < positions.size(); ++c) heap.push({gain_of(c), c});
  MulticoverChoice out;
  while (out.met_area < target_area && !heap.empty()) {
    Entry top = heap.top();
    heap.pop();
    top.gain = gain_of(top.index);
    if (!(top.gain > 0.0)) continue;
    if (!heap.empty() && Entry{top.gain, top.index} < heap.top()) {
      heap.push(top);  // stale: another may gain more now
      continue;
    }
    for (auto id : seen[top.index]) {
      const bool was = demand.met(id);
      demand.add(id, positions[top.index]);
      if (!was && demand.met(id)) out.met_area += patches[id].area;
    }
    out.chosen.push_back(top.index);
    out.gain.push_back(top.gain);
  }
  return out;
}

}  // namespace sightline
