#include "core/guards/view_region.hpp"

#include <algorithm>

namespace sightline {

ViewRegion view_region(const Patch& patch, const SensorConstraints& sensor, double range_cap) {
  ViewRegion r;
  r.apex = patch.centre;
  r.axis = patch.normal;
  r.cos_half_angle = sensor.cos_max_incidence();
  r.r_min = sensor.min_range;
  r.r_max = std::min(sensor.max_range, range_cap);
  r.two_sided = sensor.two_sided;
  return r;
}

Vec3 sample_view_direction(const ViewRegion& region, Rng& rng) {
  // cos(theta) uniform in [cos_half_angle, 1] is uniform in solid angle over the cap.
  const double c = rng.uniform(region.cos_half_angle, 1.0);
  const double s = std::sqrt(std::max(0.0, 1.0 - c * c));
  const double phi = rng.uniform(0.0, 2.0 * kPi);
  const Vec3 u = any_orthogonal(region.axis);
  const Vec3 v = region.axis.cross(u);
  Vec3 d = c * region.axis + s * (std::cos(phi) * u + std::sin(phi) * v);
  if (region.two_sided && rng.uniform() < 0.5) d = -d;
  return d;
}

double sample_volume_radius(double a, double b, Rng& rng) {
  const double a3 = a * a * a, b3 = b * b * b;
  return std::cbrt(a3 + rng.uniform() * (b3 - a3));
}

Vec3 sample_view_point(const ViewRegion& region, Rng& rng) {
  const Vec3 d = sample_view_direction(region, rng);
  return region.apex + sample_volume_radius(region.r_min, region.r_max, rng) * d;
}

double exit_distance(const Aabb& box, const Vec3& p, const Vec3& d) {
  double t = kInf;
  for (int i = 0; i < 3; ++i) {
    if (d[i] > 0) t = std::min(t, (box.max[i] - p[i]) / d[i]);
    if (d[i] < 0) t = std::min(t, (box.min[i] - p[i]) / d[i]);
  }
  return std::max(0.0, t);
}

}  // namespace sightline
