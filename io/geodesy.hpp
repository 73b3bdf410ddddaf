#pragma once
// The model frame on the globe: Sightline's x east, y north, z up metres are a local ENU frame
// whose origin sits at a WGS84 point. Exact ellipsoidal conversion (GeographicLib's
// LocalCartesian), not a flat-earth formula, so kilometre-sized plans stay centimetre-exact.
#include <array>
#include <memory>
#include <string>

#include "core/math.hpp"

namespace sightline::io {

// WGS84 latitude and longitude in degrees; altitude in metres. For the origin the altitude is
// the one the user gives (AMSL, as QGroundControl and Google Earth show it); see docs/missions.md
// for how it is used as the ellipsoid height of the local frame.
struct GeoPoint {
  double lat = 0.0;
  double lon = 0.0;
  double alt = 0.0;
};

// The altitudes (metres above mean sea level) a geo point may have.
inline constexpr double kMinAltitude = -1000.0;
inline constexpr double kMaxAltitude = 100000.0;

// Throws ParameterError(flag) unless lat is in [-90, 90], lon in [-180, 180], alt in
// [kMinAltitude, kMaxAltitude] and all three are finite.
void validate_geo_point(const GeoPoint& p, const std::string& flag);

class LocalFrame {
 public:
  explicit LocalFrame(const GeoPoint& origin);
  ~LocalFrame();
  LocalFrame(const LocalFrame&) = delete;
  LocalFrame& operator=(const LocalFrame&) = delete;

  const GeoPoint& origin() const { return origin_; }
  // ENU metres (origin frame) -> geodetic; alt is origin.alt + the height above the origin's
  // ellipsoid height.
  GeoPoint to_geo(const Vec3& enu) const;
  Vec3 to_local(const GeoPoint& g) const;
  // A direction given in the origin's ENU axes, expressed in the ENU axes at `enu` (east, north,
  // up there). Over kilometres the two differ by the meridian convergence, ~0.01 degrees per km.
  Vec3 direction_at(const Vec3& enu, const Vec3& direction) const;

 private:
  struct Impl;
  GeoPoint origin_;
  std::unique_ptr<Impl> impl_;
};

// Compass heading in degrees [0, 360) of a direction in local ENU axes (0 = north, clockwise);
// `fallback` when the direction has no horizontal part.
double compass_heading_deg(const Vec3& enu_direction, double fallback);
// Elevation of a direction above the horizontal, degrees in [-90, 90] (0 for a zero vector).
double elevation_deg(const Vec3& enu_direction);

}  // namespace sightline::io
