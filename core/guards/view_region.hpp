#pragma once
// The region from which a patch can be seen, ignoring occlusion: the spherical shell
// min_range <= r <= max_range intersected with the cone of half-angle max_incidence about the
// patch normal (both cones when two-sided). Guard candidates are drawn from it.
#include "core/geometry/patches.hpp"
#include "core/random.hpp"
#include "core/geometry/sensor.hpp"

namespace sightline {

struct ViewRegion {
  Vec3 apex;              // the patch centre
  Vec3 axis;              // unit patch normal
  double cos_half_angle;  // cos(max_incidence)
  double r_min;
  double r_max;           // finite: callers cap an unlimited range (e.g. at the workspace size)
  bool two_sided;
};

// `range_cap` bounds r_max when the sensor has no range limit (it must be finite and > r_min).
ViewRegion view_region(const Patch& patch, const SensorConstraints& sensor, double range_cap);

// A unit direction uniform over the region's solid angle (either cone, equally, if two-sided).
Vec3 sample_view_direction(const ViewRegion& region, Rng& rng);

// A radius in [a, b] distributed as r^2 (so that points along uniformly drawn directions fill
// volume uniformly). Requires 0 <= a <= b.
double sample_volume_radius(double a, double b, Rng& rng);

// Distance from p (inside the box) along the unit direction d to the box's boundary: where a
// view ray leaves the workspace.
double exit_distance(const Aabb& box, const Vec3& p, const Vec3& d);

// A point uniform over the region's volume.
Vec3 sample_view_point(const ViewRegion& region, Rng& rng);

}  // namespace sightline
