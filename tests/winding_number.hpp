#pragma once
// Generalized winding number (Jacobson et al. 2013): the signed solid angle the mesh subtends
// at p over 4 pi. About 1 inside a closed outward-facing solid, 0 outside, and a graceful
// "insideness" for open, nested or interpenetrating meshes; the independent checker of
// "this guard sits inside a solid".
#include <cmath>

#include "core/geometry/mesh.hpp"

namespace sightline::test {

inline double winding_number(const Mesh& mesh, const Vec3& p) {
  double sum = 0.0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const Vec3 a = mesh.corner(t, 0) - p, b = mesh.corner(t, 1) - p, c = mesh.corner(t, 2) - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    // Van Oosterom & Strackee: tan(omega / 2) = det / denominator.
    const double det = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2.0 * std::atan2(det, den);
  }
  return sum / (4.0 * kPi);
}

}  // namespace sightline::test
