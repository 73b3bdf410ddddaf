#pragma once
// The merge searches' memo of pairs that found no change (guard_merge for one view,
// view_merge for K views): a pair is tried again only once what it would lose or the slack it
// may spend has changed, since the same test on the same patches rarely turns out otherwise.
// A pair is two guard indices (a single guard is the pair (g, g)).
#include <algorithm>
#include <cstdint>
#include <span>
#include <unordered_map>

#include "core/random.hpp"

namespace sightline {

class FailedPairs {
 public:
  // Order-free key of the pair (a, b); indices below 2^32.
  static std::uint64_t key(std::uint64_t a, std::uint64_t b) {
    return std::min(a, b) << 32 | std::max(a, b);
  }
  // A digest of the patch ids a pair would lose.
  static std::uint64_t digest(std::span<const std::uint32_t> lost) {
    std::uint64_t d = lost.size();
    for (auto id : lost) d = hash_combine(d, id);
    return d;
  }

  // Did this pair fail before, losing the same patches with at least this much slack?
  bool known(std::uint64_t key, std::uint64_t lost, double slack) const {
    const auto it = failed_.find(key);
    return it != failed_.end() && it->second.lost == lost && it->second.slack >= slack;
  }
  void record(std::uint64_t key, std::uint64_t lost, double slack) { failed_[key] = {lost, slack}; }
  void clear() { failed_.clear(); }

 private:
  struct Failed {
    std::uint64_t lost = 0;
    double slack = 0.0;
  };
  std::unordered_map<std::uint64_t, Failed> failed_;
};

}  // namespace sightline
