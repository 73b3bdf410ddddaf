#include "core/guards/score_estimate.hpp"

#include <algorithm>
#include <cmath>

namespace sightline {

namespace {

// One estimator for both weightings: weight_of(i) is the weight of ids[i].
template <class WeightOf>
AreaEstimate estimate_seen(const VisibilityKernel& kernel, const Vec3& v,
                           std::span<const std::uint32_t> ids, WeightOf weight_of, double total,
                           std::size_t samples, Rng& rng, std::vector<std::uint32_t>* exact_seen) {
  AreaEstimate e;
  thread_local std::vector<std::uint32_t> pick, seen;
  if (ids.size() <= samples || !(total > 0.0)) {
    kernel.unoccluded_from(v, ids, seen);
    // seen is an ascending subset of ids: walk both.
    std::size_t i = 0;
    for (auto id : seen) {
      while (ids[i] != id) ++i;
      e.value += weight_of(i);
    }
    e.exact = true;
    e.rays = ids.size();
    if (exact_seen) *exact_seen = seen;
    return e;
  }
  // One pass over the cumulative weight: slice j's point is (j + u_j) * total / samples.
  pick.clear();
  const double slice = total / static_cast<double>(samples);
  double next = rng.uniform() * slice, acc = 0.0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < ids.size() && j < samples; ++i) {
    acc += weight_of(i);
    while (j < samples && next < acc) {
      pick.push_back(ids[i]);
      ++j;
      next = (static_cast<double>(j) + rng.uniform()) * slice;
    }
  }
  // Round-off can leave the last point just past the summed weights: it belongs to the last id.
  while (j++ < samples) pick.push_back(ids.back());
  kernel.unoccluded_from(v, pick, seen);  // repeated ids come back repeated
  const double m = static_cast<double>(samples);
  const double p = static_cast<double>(seen.size()) / m;
  e.value = total * p;
  e.sigma = total * std::sqrt(std::max(p * (1.0 - p), 1.0 / m) / m);
  e.rays = samples;
  return e;
}

}  // namespace

AreaEstimate estimate_seen_area(const VisibilityKernel& kernel, const Vec3& v,
                                std::span<const std::uint32_t> ids, std::span<const double> area,
                                double total, std::size_t samples, Rng& rng,
                                std::vector<std::uint32_t>* exact_seen) {
  return estimate_seen(
      kernel, v, ids, [&](std::size_t i) { return area[ids[i]]; }, total, samples, rng, exact_seen);
}

AreaEstimate estimate_seen_weight(const VisibilityKernel& kernel, const Vec3& v,
                                  std::span<const std::uint32_t> ids,
                                  std::span<const double> weight, double total, std::size_t samples,
                                  Rng& rng, std::vector<std::uint32_t>* exact_seen) {
  return estimate_seen(
      kernel, v, ids, [&](std::size_t i) { return weight[i]; }, total, samples, rng, exact_seen);
}

}  // namespace sightline
