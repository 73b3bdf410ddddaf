#pragma once
// Where a patch can be seen from, ignoring occlusion, as the visibility kernel counts a patch
// seen: from v when its centre c satisfies min_range <= |v - c| <= max_range and the angle
// between v - c and the normal is at most the incidence limit (either normal when two-sided).
// That set (a spherical sector, or two) is grown by `slack` metres, which absorbs the kernel's
// float round-off. The test against a ball answers "cannot see" only when no point of the ball
// lies in the grown set, so every "cannot see" is a proof; a camera's frustum and occlusion only
// remove views, so the proof holds for them too.
#include "core/geometry/patches.hpp"
#include "core/geometry/sensor.hpp"

namespace sightline {

struct ViewEnclosure {
  Vec3 centre;
  Vec3 normal;                  // unit
  double cos_t = 0, sin_t = 1;  // of the incidence limit
  double r_min = 0, r_max = kInf;
  bool two_sided = false;
  double slack = 0;  // metres
};

ViewEnclosure view_enclosure(const Patch& patch, const SensorConstraints& sensor, double slack);

// Some point within `radius` of `at` may see the patch: a necessary condition (radius 0 asks
// about the point itself). False is a proof that no point of that ball sees it.
bool may_see(const ViewEnclosure& e, const Vec3& at, double radius);

}  // namespace sightline
