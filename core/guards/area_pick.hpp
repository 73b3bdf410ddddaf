#pragma once
// A patch drawn with probability proportional to its area (or any non-negative weight): the
// pick shared by the merge's draws (core/guards/guard_merge) and the re-solve's sampled pool
// (core/guards/cover_resolve). One uniform number per pick, so a stream seeded per item gives
// the same pick whatever the thread count.
#include <cstddef>
#include <span>
#include <vector>

#include "core/random.hpp"

namespace sightline {

class AreaPick {
 public:
  AreaPick() = default;
  // weights[i] >= 0; a weight of 0 is never picked.
  explicit AreaPick(std::span<const double> weights);
  void add(double weight) { cumulative_.push_back(total_ += weight); }
  void clear() { cumulative_.clear(), total_ = 0.0; }

  double total() const { return total_; }
  std::size_t size() const { return cumulative_.size(); }
  // An index in [0, size()), by weight. Precondition: total() > 0. Draws one rng.uniform().
  std::size_t pick(Rng& rng) const;

 private:
  std::vector<double> cumulative_;
  double total_ = 0.0;
};

}  // namespace sightline
