#include "core/camera/frame.hpp"

#include <cmath>

namespace sightline {

CameraFrame camera_frame(const Orientation& o) {
  const double y = deg_to_rad(o.yaw_deg), p = deg_to_rad(o.pitch_deg);
  CameraFrame f;
  f.forward = Vec3(std::cos(p) * std::cos(y), std::cos(p) * std::sin(y), std::sin(p));
  f.right = Vec3(std::sin(y), -std::cos(y), 0.0);
  f.up = f.right.cross(f.forward);
  return f;
}

Orientation orientation_towards(const Vec3& d) {
  const double horizontal = std::hypot(d.x(), d.y());
  Orientation o;
  o.yaw_deg = horizontal > 0.0 ? rad_to_deg(std::atan2(d.y(), d.x())) : 0.0;
  o.pitch_deg = rad_to_deg(std::atan2(d.z(), horizontal));
  return o;
}

double wrap_yaw_deg(double yaw_deg) {
  double y = std::fmod(yaw_deg, 360.0);
  if (y <= -180.0) y += 360.0;
  if (y > 180.0) y -= 360.0;
  return y;
}

}  // namespace sightline
