#pragma once
// A floor-plan camera: an angular sector of full angle fov_deg around a heading, the 2D
// counterpart of core/camera/. The heading is measured from +x towards +y, degrees. A point q is
// in view from v with heading h when the angle between q - v and (cos h, sin h) is at most
// fov / 2 — on top of range, incidence and occlusion (core/planar/visibility.hpp). fov = 360
// sees every direction, but guards still carry a heading.
#include <optional>

#include "core/math.hpp"
#include "core/planar/predicates.hpp"

namespace sightline {

struct PlanarSector {
  double fov_deg = 90.0;                    // full angle, (0, 360]
  std::optional<double> fixed_heading_deg;  // nullopt: the heading is chosen per guard

  // Throws ParameterError naming the setting (fov, yaw).
  void validate() const;
  double half_rad() const { return 0.5 * deg_to_rad(fov_deg); }
};

// One sector placed at a heading: the in-view test on directions.
class SectorView {
 public:
  // heading in radians (any value), half angle in radians, [0, pi].
  SectorView(double heading_rad, double half_rad);
  static SectorView of(const PlanarSector& sector, double heading_deg) {
    return SectorView(deg_to_rad(heading_deg), sector.half_rad());
  }
  // Is direction d within the half angle of the heading? The angle is taken by atan2, so the
  // test is well conditioned at every width. d = 0 is in view.
  bool contains(const Vec2& d) const;

 private:
  Vec2 forward_;
  double half_;
};

// The signed angle from a to b, radians in [-pi, pi].
double signed_angle(const Vec2& a, const Vec2& b);

}  // namespace sightline
