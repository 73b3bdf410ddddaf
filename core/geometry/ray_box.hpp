#pragma once
// A ray against an axis-aligned box (slabs).
#include <algorithm>

#include "core/math.hpp"

namespace sightline {

// Clips the ray origin + t * d, t in [lo, hi], to the box: narrows [lo, hi] to the part inside
// it. False when the ray misses the box (then lo > hi or an axis-parallel ray lies outside).
inline bool clip_ray_to_box(const Aabb& box, const Vec3& origin, const Vec3& d, double& lo,
                            double& hi) {
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (origin[i] < box.min[i] || origin[i] > box.max[i]) return false;
      continue;
    }
    double a = (box.min[i] - origin[i]) / d[i], b = (box.max[i] - origin[i]) / d[i];
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
  }
  return lo <= hi;
}

}  // namespace sightline
