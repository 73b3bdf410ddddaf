#include "core/guards/view_enclosure.hpp"

#include <algorithm>
#include <cmath>

namespace sightline {

ViewEnclosure view_enclosure(const Patch& patch, const SensorConstraints& sensor, double slack) {
  ViewEnclosure e;
  e.centre = patch.centre;
  e.normal = patch.normal.normalized();
  const double t = deg_to_rad(sensor.max_incidence_deg);
  e.cos_t = std::cos(t);
  e.sin_t = std::sin(t);
  e.r_min = sensor.min_range;
  e.r_max = sensor.max_range;
  e.two_sided = sensor.two_sided;
  e.slack = slack;
  return e;
}

bool may_see(const ViewEnclosure& e, const Vec3& at, double radius) {
  const Vec3 u = at - e.centre;
  const double len = u.norm();
  const double pad = radius + e.slack;
  // Every point of the ball is within len + radius of the centre and at least len - radius.
  if (len - pad > e.r_max) return false;
  if (len + pad < e.r_min) return false;
  if (len <= pad) return true;
  // Distance from `at` to the (convex, half-angle <= 90 degrees) cone about the normal, in the
  // half-plane of the axis: a along the axis, b away from it. The cone's edge runs along
  // (cos t, sin t); inside when the point is within that angle; the apex is nearest when the
  // point projects behind it.
  const double a = u.dot(e.normal);
  const double b = std::sqrt(std::max(0.0, len * len - a * a));
  auto cone_distance = [&](double axial) {
    if (b * e.cos_t <= axial * e.sin_t) return 0.0;  // inside
    if (axial * e.cos_t + b * e.sin_t <= 0.0) return len;
    return b * e.cos_t - axial * e.sin_t;
  };
  double d = cone_distance(a);
  if (e.two_sided) d = std::min(d, cone_distance(-a));
  return d <= pad;
}

}  // namespace sightline
