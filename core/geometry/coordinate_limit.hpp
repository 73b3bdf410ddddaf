#pragma once
// The largest coordinate Sightline accepts anywhere (mesh vertices after scaling, viewpoints,
// plan.json points, starts, workspaces): |x|, |y|, |z| <= kMaxCoordinate metres. Why 1e15 m:
// the ray caster hands Embree single-precision rays, and Embree aborts (an assertion, not an
// error) on an origin beyond about 1.8e18; 1e15 keeps every recentred ray end (up to twice the
// limit) far inside that, while any real site (the Earth is 1.3e7 m across) is far below it.
// Readers refuse a point beyond it by file and row; the ray caster refuses it again, so no
// caller can reach Embree with one.
#include <cmath>
#include <string>

#include "core/math.hpp"

namespace sightline {

inline constexpr double kMaxCoordinate = 1e15;

// The smallest model (bounding-box diagonal, metres) the mesh builder accepts. Below it the ray
// caster's float products (squared lengths, triple products) fall under float's smallest
// normal number and flush to zero: a 1e-30 m cube was then "flipped" by the facing step.
inline constexpr double kMinModelSize = 1e-10;

// True when every coordinate is finite and within +-kMaxCoordinate (false for NaN).
inline bool within_coordinate_limit(const Vec3& p) {
  return std::abs(p.x()) <= kMaxCoordinate && std::abs(p.y()) <= kMaxCoordinate &&
         std::abs(p.z()) <= kMaxCoordinate;
}

// "a coordinate beyond +-1e15 m" or "a NaN or infinite coordinate": why `p` is refused.
inline std::string coordinate_limit_reason(const Vec3& p) {
  return p.allFinite() ? "a coordinate beyond +-1e15 m (the coordinate limit)"
                       : "a NaN or infinite coordinate";
}

}  // namespace sightline
