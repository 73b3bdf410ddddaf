#include "core/free_space/triangle_box.hpp"

namespace sightline {
namespace {

// Projections of the three vertices on `axis` against the box's projection radius.
bool separated(const Vec3& axis, const Vec3& v0, const Vec3& v1, const Vec3& v2,
               const Vec3& half) {
  const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
  const double r = half.x() * std::abs(axis.x()) + half.y() * std::abs(axis.y()) +
                   half.z() * std::abs(axis.z());
  // A relative slack keeps touching contacts (and round-off around them) as overlap.
  const double slack = 1e-12 * (r + std::abs(p0) + std::abs(p1) + std::abs(p2));
  return std::min({p0, p1, p2}) > r + slack || std::max({p0, p1, p2}) < -r - slack;
}

}  // namespace

bool triangle_box_overlap(const Vec3& centre, const Vec3& half, const Vec3& a, const Vec3& b,
                          const Vec3& c) {
  // Work in the box's frame.
  const Vec3 v0 = a - centre, v1 = b - centre, v2 = c - centre;
  // Box face normals: the triangle's bounding box against the box.
  for (int i = 0; i < 3; ++i) {
    const double lo = std::min({v0[i], v1[i], v2[i]}), hi = std::max({v0[i], v1[i], v2[i]});
    if (lo > half[i] || hi < -half[i]) return false;
  }
  const Vec3 e[3] = {v1 - v0, v2 - v1, v0 - v2};
  // Edge x axis cross products. A zero axis (edge parallel to a box axis) separates nothing.
  for (const Vec3& edge : e) {
    for (int i = 0; i < 3; ++i) {
      const Vec3 axis = Vec3::Unit(i).cross(edge);
      if (axis.squaredNorm() == 0.0) continue;
      if (separated(axis, v0, v1, v2, half)) return false;
    }
  }
  // The triangle's plane.
  const Vec3 n = e[0].cross(e[1]);
  if (n.squaredNorm() > 0.0) {
    const double d = n.dot(v0);
    const double r = half.x() * std::abs(n.x()) + half.y() * std::abs(n.y()) +
                     half.z() * std::abs(n.z());
    if (std::abs(d) > r * (1.0 + 1e-12) + 1e-300) return false;
  }
  return true;
}

}  // namespace sightline
