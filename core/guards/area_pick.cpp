#include "core/guards/area_pick.hpp"

#include <algorithm>

namespace sightline {

AreaPick::AreaPick(std::span<const double> weights) {
  cumulative_.reserve(weights.size());
  for (double w : weights) add(w);
}

std::size_t AreaPick::pick(Rng& rng) const {
  const double u = rng.uniform() * total_;
  // The first prefix sum above u; clamped for the rounding of u close to the total.
  const auto at = std::upper_bound(cumulative_.begin(), cumulative_.end(), u);
  return std::min<std::size_t>(at - cumulative_.begin(), cumulative_.size() - 1);
}

}  // namespace sightline
