#include "core/geometry/patch_bounds.hpp"

#include <algorithm>
#include <cmath>

namespace sightline {
namespace {

// Radians / relative range: far above the float round-off of the per-patch test.
constexpr double kMargin = 1e-5;

}  // namespace

PatchBounds::PatchBounds(const PatchSet& patches, std::size_t first, std::size_t count,
                         std::size_t run, const SensorConstraints& sensor, double slack)
    : sensor_(sensor) {
  const double limit = deg_to_rad(sensor.max_incidence_deg);
  for (std::size_t b = first; b < first + count; b += run) {
    const std::size_t e = std::min(first + count, b + run);
    Aabb box;
    Vec3 mean = Vec3::Zero();
    for (std::size_t i = b; i < e; ++i) {
      box.add(patches.patches[i].centre);
      mean += patches.patches[i].normal;
    }
    Run r;
    r.centre = box.centre();
    r.radius = 0.0;
    for (std::size_t i = b; i < e; ++i)
      r.radius = std::max(r.radius, (patches.patches[i].centre - r.centre).norm());
    r.radius = r.radius * (1 + 1e-9) + slack;
    double cone = kPi;
    r.axis = Vec3::UnitZ();
    if (mean.norm() > 1e-9) {
      r.axis = mean.normalized();
      double min_cos = 1.0;
      for (std::size_t i = b; i < e; ++i)
        min_cos = std::min(min_cos, r.axis.dot(patches.patches[i].normal));
      cone = std::acos(std::clamp(min_cos, -1.0, 1.0)) + 1e-9;
    }
    const double may = limit + cone;
    const double all = limit - cone - kMargin;
    r.may_always = may >= kPi;
    r.cos_may = std::cos(std::min(may, kPi));
    r.sin_may = std::sin(std::min(may, kPi));
    r.all_never = all < 0.0;
    r.cos_all = std::cos(std::max(all, 0.0));
    r.sin_all = std::sin(std::max(all, 0.0));
    runs_.push_back(r);
  }
}

// Some patch of the run may be within the limit on the side whose normal makes angle t with
// the direction to v (cos t given): t <= may + beta, beta = asin(radius / dist).
bool PatchBounds::side_may(const Run& r, double cos_t, double sin_beta, double cos_beta) const {
  if (r.may_always) return true;
  // may + beta >= pi  <=>  beta >= pi - may  <=>  sin(beta) >= sin(may) when may >= pi/2.
  if (r.cos_may <= 0.0 && sin_beta >= r.sin_may) return true;
  return cos_t >= r.cos_may * cos_beta - r.sin_may * sin_beta;  // cos(may + beta)
}

// Every patch is within the limit: t <= all - beta (needs beta <= all).
bool PatchBounds::side_all(const Run& r, double cos_t, double sin_beta, double cos_beta) const {
  if (r.all_never) return false;
  if (r.cos_all >= 0.0 && sin_beta > r.sin_all) return false;  // beta > all (all < pi/2)
  return cos_t >= r.cos_all * cos_beta + r.sin_all * sin_beta;  // cos(all - beta)
}

BoundVerdict PatchBounds::classify(std::size_t i, const Vec3& v) const {
  const Run& r = runs_[i];
  const Vec3 d = v - r.centre;
  const double dist2 = d.squaredNorm();
  const double dist = std::sqrt(dist2);
  if (dist - r.radius > sensor_.max_range) return BoundVerdict::None;
  if (dist + r.radius < sensor_.min_range) return BoundVerdict::None;
  if (dist <= r.radius) return BoundVerdict::Some;
  const double sin_beta = r.radius / dist;
  const double cos_beta = std::sqrt(std::max(0.0, 1.0 - sin_beta * sin_beta));
  const double cos_t = r.axis.dot(d) / dist;
  const bool front = side_may(r, cos_t, sin_beta, cos_beta);
  const bool back = sensor_.two_sided && side_may(r, -cos_t, sin_beta, cos_beta);
  if (!front && !back) return BoundVerdict::None;
  const bool in_range = dist + r.radius <= sensor_.max_range * (1 - kMargin) &&
                        dist - r.radius >= sensor_.min_range * (1 + kMargin) + kMargin * dist;
  if (!in_range) return BoundVerdict::Some;
  if (side_all(r, cos_t, sin_beta, cos_beta)) return BoundVerdict::All;
  if (sensor_.two_sided && side_all(r, -cos_t, sin_beta, cos_beta)) return BoundVerdict::All;
  return BoundVerdict::Some;
}

}  // namespace sightline
