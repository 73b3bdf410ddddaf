#include "core/visibility.hpp"

#include <algorithm>

#include "core/parallel.hpp"

namespace sightline {

VisibilityKernel::VisibilityKernel(const RayCaster& caster, const PatchSet& patches,
                                   const SensorConstraints& constraints)
    : caster_(caster), patches_(patches), constraints_(constraints) {
  constraints_.validate();
  cos_limit_ = constraints_.cos_max_incidence();
  // A k-d tree only pays when the range is small against the model.
  range_limited_ = std::isfinite(constraints_.max_range) &&
                   constraints_.max_range < caster.bounds().diagonal();
  if (range_limited_) index_ = std::make_unique<PatchIndex>(patches);
}

VisibilityKernel::~VisibilityKernel() = default;

bool VisibilityKernel::within_constraints(std::uint32_t id, const Vec3& v) const {
  const Patch& p = patches_.patches[id];
  const Vec3 d = v - p.centre;
  const double dist2 = d.squaredNorm();
  if (dist2 > constraints_.max_range * constraints_.max_range) return false;
  if (dist2 < constraints_.min_range * constraints_.min_range) return false;
  if (!(dist2 > 0.0)) return false;
  double c = p.normal.dot(d);
  if (constraints_.two_sided) c = std::abs(c);
  // c / |d| >= cos_limit, written without the square root; c > 0 rejects grazing views.
  return c > 0.0 && c * c >= cos_limit_ * cos_limit_ * dist2;
}

Segment VisibilityKernel::sight_line(std::uint32_t id, const Vec3& v) const {
  const Patch& p = patches_.patches[id];
  const double side = p.normal.dot(v - p.centre) >= 0.0 ? 1.0 : -1.0;
  return {p.centre + (side * caster_.surface_epsilon()) * p.normal, v};
}

void VisibilityKernel::cull(const Vec3& v, std::span<const std::uint8_t> skip,
                            std::vector<std::uint32_t>& out) const {
  auto consider = [&](std::uint32_t id) {
    if (!skip.empty() && skip[id]) return;
    if (within_constraints(id, v)) out.push_back(id);
  };
  if (index_) {
    thread_local std::vector<std::uint32_t> near;
    index_->within(v, constraints_.max_range, near);
    std::sort(near.begin(), near.end());
    for (auto id : near) consider(id);
  } else {
    const auto n = static_cast<std::uint32_t>(patches_.count());
    for (std::uint32_t id = 0; id < n; ++id) consider(id);
  }
}

void VisibilityKernel::visible_from(const Vec3& v, std::vector<std::uint32_t>& seen,
                                    std::span<const std::uint8_t> skip, std::size_t* rays) const {
  thread_local std::vector<std::uint32_t> candidates;
  thread_local std::vector<Segment> segments;
  thread_local std::vector<std::uint8_t> blocked;
  candidates.clear();
  cull(v, skip, candidates);
  segments.resize(candidates.size());
  blocked.resize(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i) segments[i] = sight_line(candidates[i], v);
  caster_.occluded(segments, blocked);
  seen.clear();
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (!blocked[i]) seen.push_back(candidates[i]);
  }
  if (rays) *rays += candidates.size();
}

double VisibilityKernel::visible_area(const Vec3& v, std::span<const std::uint8_t> skip) const {
  std::vector<std::uint32_t> seen;
  visible_from(v, seen, skip);
  double area = 0.0;
  for (auto id : seen) area += patches_.patches[id].area;
  return area;
}

std::vector<std::vector<std::uint32_t>> VisibilityKernel::visible_from_each(
    std::span<const Vec3> viewpoints, std::span<const std::uint8_t> skip) const {
  std::vector<std::vector<std::uint32_t>> result(viewpoints.size());
  parallel_for(viewpoints.size(), [&](std::size_t i) { visible_from(viewpoints[i], result[i], skip); });
  return result;
}

bool VisibilityKernel::sees(const Vec3& v, std::uint32_t id) const {
  if (!within_constraints(id, v)) return false;
  const Segment s = sight_line(id, v);
  return !caster_.occluded(s.from, s.to);
}

}  // namespace sightline
