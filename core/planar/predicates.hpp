#pragma once
// Exact 2D orientation predicates for the planar kernel. Coordinates are metres; the sign is
// exact for any finite doubles (no overflow assumed), so visibility and roadmap decisions at
// touching configurations (a sight line through a vertex, a segment along a wall) are
// decided consistently instead of by round-off.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace sightline {

using Vec2 = Eigen::Vector2d;

inline double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Exact sign (+1, 0, -1) of the cross product (b - a) x (d - c), by an exact expansion sum.
int exact_cross_sign(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);

// Exact sign (+1, 0, -1) of the cross product (b - a) x (d - c). A floating-point filter
// answers almost every call; near-zero cases fall back to exact_cross_sign. Inline because the
// visibility and roadmap kernels call it for every wall a sight line passes.
inline int cross_sign(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double ux = b.x() - a.x(), uy = b.y() - a.y();
  const double vx = d.x() - c.x(), vy = d.y() - c.y();
  const double l = ux * vy, r = uy * vx;
  const double det = l - r;
  // Differences and products each carry relative error <= 2^-53; 8 ulps of the magnitude
  // bounds the total error, so a larger determinant has the right sign.
  const double bound = 8.9e-16 * (std::abs(l) + std::abs(r));
  if (det > bound) return 1;
  if (det < -bound) return -1;
  return exact_cross_sign(a, b, c, d);
}

// Exact sign of the turn a -> b -> c: +1 left (counter-clockwise), -1 right, 0 collinear.
inline int orient(const Vec2& a, const Vec2& b, const Vec2& c) { return cross_sign(a, b, a, c); }

// Given orient(p, q, w) == 0: does w lie on the closed segment [p, q]? (Exact.)
inline bool on_collinear_segment(const Vec2& p, const Vec2& q, const Vec2& w) {
  return std::min(p.x(), q.x()) <= w.x() && w.x() <= std::max(p.x(), q.x()) &&
         std::min(p.y(), q.y()) <= w.y() && w.y() <= std::max(p.y(), q.y());
}

// Euclidean distance from p to the closed segment [a, b].
double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b);
// Distance between closed segments [a, b] and [c, d] (0 when they intersect).
double segment_segment_distance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);
// Do the closed segments [a, b] and [c, d] share a point? (Exact.)
bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);

}  // namespace sightline
