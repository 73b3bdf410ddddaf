#pragma once
// Estimate, then verify: the unguarded area a candidate viewpoint sees, estimated from a
// stratified, area-weighted sample of its cull set (the unguarded patches passing range and
// incidence), so a round casts a few thousand rays per candidate instead of one per patch in
// range. Only the winner's visible set is computed exactly (core/guards/surface_workspace.cpp).
#include <cstdint>
#include <span>
#include <vector>

#include "core/geometry/visibility.hpp"
#include "core/random.hpp"

namespace sightline {

struct AreaEstimate {
  double value = 0.0;  // m^2; unbiased: E[value] = the exact seen area of the cull set
  double sigma = 0.0;  // upper estimate of value's standard error, m^2 (0 when exact)
  bool exact = false;  // every patch was cast (the cull set had at most `samples` patches)
  std::size_t rays = 0;
};

// The area seen from v among `ids` (ascending patch ids whose areas, area[id], sum to `total`).
// The ids' cumulative area is cut into `samples` equal slices (ids are Morton-ordered, so the
// slices are spatial strata) and each slice casts one ray, to the patch under a uniform point
// of the slice (probability proportional to area). value = total / samples * (sampled rays
// unoccluded). Per slice the seen indicator has variance p_j (1 - p_j), and the sum of these
// is at most samples * p (1 - p) for the overall seen fraction p (concavity), so
//   sd(value) <= total * sqrt(p (1 - p) / samples) <= total / (2 sqrt(samples));
// sigma is that bound at the estimated p (floored at p (1 - p) = 1 / samples). When there are
// no more ids than samples every patch is cast: value is exact and `exact_seen` (if given)
// receives the seen ids. Draws one uniform per slice from rng; deterministic for its state.
AreaEstimate estimate_seen_area(const VisibilityKernel& kernel, const Vec3& v,
                                std::span<const std::uint32_t> ids, std::span<const double> area,
                                double total, std::size_t samples, Rng& rng,
                                std::vector<std::uint32_t>* exact_seen = nullptr);

// The same with a weight per id (weight[i] for ids[i], summing to `total`) instead of areas
// by id: the weight seen from v, e.g. the demand a view would meet (core/guards/view_demand.hpp).
// Slices cut the cumulative weight; the bounds on sigma hold as above.
AreaEstimate estimate_seen_weight(const VisibilityKernel& kernel, const Vec3& v,
                                  std::span<const std::uint32_t> ids,
                                  std::span<const double> weight, double total, std::size_t samples,
                                  Rng& rng, std::vector<std::uint32_t>* exact_seen = nullptr);

}  // namespace sightline
