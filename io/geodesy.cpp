#include "io/geodesy.hpp"

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <vector>

#include "core/error.hpp"

namespace sightline::io {

void validate_geo_point(const GeoPoint& p, const std::string& flag) {
  if (!std::isfinite(p.lat) || !std::isfinite(p.lon) || !std::isfinite(p.alt)) {
    throw ParameterError(flag, "latitude, longitude and altitude must be finite numbers");
  }
  if (p.lat < -90.0 || p.lat > 90.0) {
    throw ParameterError(flag, "latitude " + std::to_string(p.lat) + " is outside [-90, 90]");
  }
  if (p.lon < -180.0 || p.lon > 180.0) {
    throw ParameterError(flag, "longitude " + std::to_string(p.lon) + " is outside [-180, 180]");
  }
  // From below the Dead Sea shore to far above any drone: beyond it the altitude is a typo, and
  // a far one puts the mission's frame at the antipode or collapses it.
  if (p.alt < kMinAltitude || p.alt > kMaxAltitude) {
    throw ParameterError(flag,
                         "altitude " + std::to_string(p.alt) + " m is outside [-1000, 100000]");
  }
}

struct LocalFrame::Impl {
  GeographicLib::LocalCartesian lc;
};

LocalFrame::LocalFrame(const GeoPoint& origin)
    : origin_(origin),
      impl_(std::make_unique<Impl>(Impl{GeographicLib::LocalCartesian(origin.lat, origin.lon,
                                                                      origin.alt)})) {}

LocalFrame::~LocalFrame() = default;

GeoPoint LocalFrame::to_geo(const Vec3& enu) const {
  GeoPoint g;
  impl_->lc.Reverse(enu.x(), enu.y(), enu.z(), g.lat, g.lon, g.alt);
  return g;
}

Vec3 LocalFrame::to_local(const GeoPoint& g) const {
  double x, y, z;
  impl_->lc.Forward(g.lat, g.lon, g.alt, x, y, z);
  return {x, y, z};
}

Vec3 LocalFrame::direction_at(const Vec3& enu, const Vec3& direction) const {
  // GeographicLib's M maps a vector in the ENU axes at the point to the origin's axes
  // (v0 = M v1, row-major), so the point's axes are M^T v0.
  double lat, lon, h;
  std::vector<double> m(9);
  impl_->lc.Reverse(enu.x(), enu.y(), enu.z(), lat, lon, h, m);
  Vec3 out;
  for (int c = 0; c < 3; ++c) {
    out[c] = m[0 * 3 + c] * direction.x() + m[1 * 3 + c] * direction.y() + m[2 * 3 + c] * direction.z();
  }
  return out;
}

double compass_heading_deg(const Vec3& d, double fallback) {
  if (std::hypot(d.x(), d.y()) <= 1e-12 * d.norm() || d.norm() == 0.0) return fallback;
  double h = rad_to_deg(std::atan2(d.x(), d.y()));  // from north towards east
  if (h < 0.0) h += 360.0;
  return h >= 360.0 ? 0.0 : h;
}

double elevation_deg(const Vec3& d) {
  if (d.norm() == 0.0) return 0.0;
  return rad_to_deg(std::atan2(d.z(), std::hypot(d.x(), d.y())));
}

}  // namespace sightline::io
