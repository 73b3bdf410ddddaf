#include "render/iso_direction.hpp"

#include <cmath>

namespace sightline::render {

Vec3 default_iso_forward() {
  return Vec3(-1.0, 1.0, -1.0).normalized();
}

double projected_area(const Mesh& mesh, const Vec3& forward) {
  double sum = 0.0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const Vec3 a = mesh.corner(t, 0), b = mesh.corner(t, 1), c = mesh.corner(t, 2);
    // |((b - a) x (c - a)) . d| / 2 = area * |n . d|, without the normal's sign convention.
    sum += 0.5 * std::abs((b - a).cross(c - a).dot(forward));
  }
  return sum;
}

Vec3 widest_iso_forward(const Mesh& mesh) {
  const Vec3 classic = default_iso_forward();
  if (mesh.triangle_count() == 0) return classic;
  const double best_classic = projected_area(mesh, classic);
  Vec3 best = classic;
  double best_area = best_classic;
  // Horizontal part and drop of the classic direction: the same elevation for all eight.
  const double down = classic.z(), across = std::hypot(classic.x(), classic.y());
  for (int k = 0; k < 8; ++k) {
    const double azimuth = kPi / 4.0 * k;
    const Vec3 d(across * std::cos(azimuth), across * std::sin(azimuth), down);
    const double area = projected_area(mesh, d);
    if (area > best_area) {
      best_area = area;
      best = d;
    }
  }
  return best_area >= 1.05 * best_classic ? best.normalized() : classic;
}

}  // namespace sightline::render
