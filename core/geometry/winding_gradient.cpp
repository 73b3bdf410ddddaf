#include "core/geometry/winding_gradient.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace sightline {

WindingGradient::WindingGradient(const Mesh& mesh, std::span<const std::uint8_t> include) {
  // Each oriented use of an edge, keyed by its vertex pair in ascending order, +1 when it runs
  // from the lower index to the higher.
  std::vector<std::pair<std::uint64_t, int>> uses;
  uses.reserve(3 * mesh.triangle_count());
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    if (!include.empty() && !include[t]) continue;
    const Triangle& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = tri[static_cast<std::size_t>(k)];
      const std::uint32_t j = tri[static_cast<std::size_t>((k + 1) % 3)];
      if (i == j) continue;
      const std::uint64_t lo = std::min(i, j), hi = std::max(i, j);
      uses.emplace_back((lo << 32) | hi, i < j ? 1 : -1);
    }
  }
  std::sort(uses.begin(), uses.end());
  for (std::size_t k = 0; k < uses.size();) {
    const std::uint64_t key = uses[k].first;
    int net = 0;
    for (; k < uses.size() && uses[k].first == key; ++k) net += uses[k].second;
    if (net == 0) continue;
    const Vec3& a = mesh.vertices[key >> 32];
    const Vec3& b = mesh.vertices[key & 0xffffffffu];
    edges_.push_back({a, b, static_cast<double>(net)});
  }
}

Vec3 WindingGradient::at(const Vec3& p, double* nearest2) const {
  // A straight edge a -> b contributes (a x b)(|a| + |b|) / (|a||b|(|a||b| + a . b)) to the
  // solid angle's gradient, with a and b taken relative to p.
  Vec3 sum = Vec3::Zero();
  double near2 = std::numeric_limits<double>::infinity();
  for (const Edge& e : edges_) {
    const Vec3 a = e.a - p, b = e.b - p;
    const double la = a.norm(), lb = b.norm();
    const double den = la * lb * (la * lb + a.dot(b));
    if (den > 0.0) sum += e.weight * (la + lb) / den * a.cross(b);
    if (nearest2) {
      const Vec3 ab = e.b - e.a;
      const double l2 = ab.squaredNorm();
      const double s = l2 > 0.0 ? std::clamp(-a.dot(ab) / l2, 0.0, 1.0) : 0.0;
      near2 = std::min(near2, (a + s * ab).squaredNorm());
    }
  }
  if (nearest2) *nearest2 = near2;
  return sum / (4.0 * kPi);
}

}  // namespace sightline
