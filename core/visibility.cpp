#include "core/visibility.hpp"

#include <algorithm>

#include "core/parallel.hpp"

namespace sightline {

VisibilityKernel::VisibilityKernel(const RayCaster& caster, const PatchSet& patches,
                                   const SensorConstraints& constraints)
    : caster_(caster), patches_(patches), constraints_(constraints) {
  constraints_.validate();
  max_range2_ = constraints_.max_range * constraints_.max_range;
  min_range2_ = constraints_.min_range * constraints_.min_range;
  const double c = constraints_.cos_max_incidence();
  cos_limit2_ = c * c;
  const std::size_t n = patches.count();
  for (auto* a : {&cx_, &cy_, &cz_, &nx_, &ny_, &nz_}) a->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Patch& p = patches.patches[i];
    cx_[i] = p.centre.x(), cy_[i] = p.centre.y(), cz_[i] = p.centre.z();
    nx_[i] = p.normal.x(), ny_[i] = p.normal.y(), nz_[i] = p.normal.z();
  }
  // A k-d tree pays only when the range sphere holds a small part of the model.
  if (std::isfinite(constraints_.max_range) &&
      constraints_.max_range < 0.25 * caster.bounds().diagonal()) {
    index_ = std::make_unique<PatchIndex>(patches);
  }
}

VisibilityKernel::~VisibilityKernel() = default;

inline bool VisibilityKernel::passes(std::size_t id, double vx, double vy, double vz) const {
  const double dx = vx - cx_[id], dy = vy - cy_[id], dz = vz - cz_[id];
  const double d2 = dx * dx + dy * dy + dz * dz;
  double c = nx_[id] * dx + ny_[id] * dy + nz_[id] * dz;
  if (constraints_.two_sided) c = std::abs(c);
  // c / |d| >= cos(limit) without the square root; c > 0 rejects grazing and back views.
  return (d2 <= max_range2_) & (d2 >= min_range2_) & (c > 0.0) & (c * c >= cos_limit2_ * d2);
}

bool VisibilityKernel::within_constraints(std::uint32_t id, const Vec3& v) const {
  return passes(id, v.x(), v.y(), v.z());
}

Segment VisibilityKernel::sight_line(std::uint32_t id, const Vec3& v) const {
  const Patch& p = patches_.patches[id];
  const double side = p.normal.dot(v - p.centre) >= 0.0 ? 1.0 : -1.0;
  return {p.centre + (side * caster_.surface_epsilon()) * p.normal, v};
}

void VisibilityKernel::cull(const Vec3& v, std::span<const std::uint8_t> skip,
                            std::vector<std::uint32_t>& out) const {
  const double vx = v.x(), vy = v.y(), vz = v.z();
  if (index_) {
    thread_local std::vector<std::uint32_t> near;
    index_->within(v, constraints_.max_range, near);
    std::sort(near.begin(), near.end());
    for (auto id : near) {
      if ((skip.empty() || !skip[id]) && passes(id, vx, vy, vz)) out.push_back(id);
    }
    return;
  }
  // Blocks of 64: a branch-free pass computes the verdicts, a second compacts them.
  const std::size_t n = patches_.count();
  std::uint8_t ok[64];
  for (std::size_t b = 0; b < n; b += 64) {
    const std::size_t m = std::min<std::size_t>(64, n - b);
    for (std::size_t i = 0; i < m; ++i) ok[i] = passes(b + i, vx, vy, vz);
    if (!skip.empty()) {
      for (std::size_t i = 0; i < m; ++i) ok[i] &= !skip[b + i];
    }
    for (std::size_t i = 0; i < m; ++i) {
      if (ok[i]) out.push_back(static_cast<std::uint32_t>(b + i));
    }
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
