#include "core/planar/predicates.hpp"

#include <algorithm>
#include <cmath>

namespace sightline {

namespace {

// Knuth's two-sum: a + b == s + e exactly.
inline void two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bv = s - a;
  const double av = s - bv;
  e = (a - av) + (b - bv);
}

// Adds b to the non-overlapping expansion e[0..m) (increasing magnitude); returns new length.
int grow_expansion(double* e, int m, double b) {
  double q = b;
  for (int i = 0; i < m; ++i) {
    double s, h;
    two_sum(q, e[i], s, h);
    e[i] = h;
    q = s;
  }
  e[m] = q;
  return m + 1;
}

}  // namespace

int exact_cross_sign(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  // (b - a) x (d - c) expanded into eight products of input coordinates, each split exactly
  // into value + fma error, summed exactly; the largest component carries the sign.
  const double xs[8][2] = {{b.x(), d.y()},  {-b.x(), c.y()}, {-a.x(), d.y()}, {a.x(), c.y()},
                           {-b.y(), d.x()}, {b.y(), c.x()},  {a.y(), d.x()},  {-a.y(), c.x()}};
  double e[16];
  int m = 0;
  for (const auto& t : xs) {
    const double p = t[0] * t[1];
    const double err = std::fma(t[0], t[1], -p);
    m = grow_expansion(e, m, err);
    m = grow_expansion(e, m, p);
  }
  for (int i = m - 1; i >= 0; --i) {
    if (e[i] > 0) return 1;
    if (e[i] < 0) return -1;
  }
  return 0;
}

double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const int o1 = orient(a, b, c), o2 = orient(a, b, d);
  const int o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  if (o1 == 0 && on_collinear_segment(a, b, c)) return true;
  if (o2 == 0 && on_collinear_segment(a, b, d)) return true;
  if (o3 == 0 && on_collinear_segment(c, d, a)) return true;
  if (o4 == 0 && on_collinear_segment(c, d, b)) return true;
  return false;
}

double segment_segment_distance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (segments_intersect(a, b, c, d)) return 0.0;
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d),
                   point_segment_distance(c, a, b), point_segment_distance(d, a, b)});
}

}  // namespace sightline
