#include "core/planar/sector.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace sightline {

void PlanarSector::validate() const {
  if (!std::isfinite(fov_deg) || !(fov_deg > 0.0) || !(fov_deg <= 360.0)) {
    throw ParameterError("fov", "floor plans take one angle in (0, 360] degrees (got " +
                                    std::to_string(fov_deg) + ")");
  }
  if (fixed_heading_deg && !std::isfinite(*fixed_heading_deg)) {
    throw ParameterError("yaw", "fixed heading must be a finite number of degrees");
  }
}

SectorView::SectorView(double heading_rad, double half_rad)
    : forward_(std::cos(heading_rad), std::sin(heading_rad)), half_(half_rad) {}

bool SectorView::contains(const Vec2& d) const {
  return std::abs(signed_angle(forward_, d)) <= half_;
}

double signed_angle(const Vec2& a, const Vec2& b) {
  return std::atan2(cross2(a, b), a.dot(b));
}

}  // namespace sightline
