#include "core/geometry/winding_number.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace sightline {

double triangle_solid_angle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 x = a - p, y = b - p, z = c - p;
  const double lx = x.norm(), ly = y.norm(), lz = z.norm();
  const double det = x.dot(y.cross(z));
  const double den = lx * ly * lz + x.dot(y) * lz + y.dot(z) * lx + z.dot(x) * ly;
  return 2.0 * std::atan2(det, den);
}

namespace {

// Halves t at the midpoint of its longest edge until every edge is at most max_edge (a long
// thin triangle makes about 2 L / max_edge pieces, not (L / max_edge)^2). Returns false, with
// `out` partly filled, once it holds more than `budget` pieces.
bool bisect_into(const std::array<Vec3, 3>& t, double max_edge, std::size_t budget,
                 std::vector<std::array<Vec3, 3>>& out) {
  if (out.size() > budget) return false;
  const double e[3] = {(t[1] - t[0]).norm(), (t[2] - t[1]).norm(), (t[0] - t[2]).norm()};
  const int k = e[0] >= e[1] ? (e[0] >= e[2] ? 0 : 2) : (e[1] >= e[2] ? 1 : 2);
  if (!(max_edge > 0.0) || e[k] <= max_edge) {
    out.push_back(t);
    return true;
  }
  const Vec3& a = t[k];
  const Vec3& b = t[(k + 1) % 3];
  const Vec3& c = t[(k + 2) % 3];
  const Vec3 m = 0.5 * (a + b);
  return bisect_into({a, m, c}, max_edge, budget, out) && bisect_into({m, b, c}, max_edge, budget, out);
}

}  // namespace

WindingNumber::WindingNumber(const Mesh& mesh, std::span<const std::uint8_t> include,
                             double max_edge, std::size_t max_pieces, double accuracy)
    : accuracy_(accuracy) {
  std::vector<std::array<Vec3, 3>> source;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    if (!include.empty() && !include[t]) continue;
    source.push_back({mesh.corner(t, 0), mesh.corner(t, 1), mesh.corner(t, 2)});
    for (const Vec3& v : source.back()) box_.add(v);
  }
  // Relax the edge bound until the pieces fit the budget. A piece with edges at most e has
  // at most sqrt(3) / 4 e^2 of area, so a bound under which the area needs more pieces than
  // the budget cannot fit: doubled without building them (the same bound is reached).
  const std::size_t budget = std::max(max_pieces, source.size());
  double source_area = 0.0;
  for (const auto& t : source) source_area += 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm();
  // (1% and two pieces of slack for rounding and for the last piece, which may exceed it.)
  while (max_edge > 0.0 && source_area > (1.01 * static_cast<double>(budget) + 2.0) * 0.25 *
                                             std::sqrt(3.0) * max_edge * max_edge)
    max_edge *= 2.0;
  for (;;) {
    tris_.clear();
    bool fits = true;
    for (const auto& t : source)
      if (!(fits = bisect_into(t, max_edge, budget, tris_))) break;
    if (fits) break;
    max_edge *= 2.0;
  }
  if (tris_.empty()) return;
  nodes_.reserve(tris_.size() / 2 + 1);
  nodes_.emplace_back();
  build(0, 0, static_cast<std::uint32_t>(tris_.size()));
  for (const auto& t : tris_) area_ += 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm();
}

void WindingNumber::build(std::uint32_t id, std::uint32_t first, std::uint32_t count) {
  Node node;
  node.first = first;
  node.count = count;
  double area = 0.0;
  Vec3 weighted = Vec3::Zero();
  Aabb centroids;
  for (std::uint32_t i = first; i < first + count; ++i) {
    const auto& t = tris_[i];
    const Vec3 n2 = (t[1] - t[0]).cross(t[2] - t[0]);
    const Vec3 g = (t[0] + t[1] + t[2]) / 3.0;
    node.normal_area += 0.5 * n2;
    area += 0.5 * n2.norm();
    weighted += 0.5 * n2.norm() * g;
    centroids.add(g);
  }
  node.centre = area > 0.0 ? Vec3(weighted / area) : centroids.centre();
  for (std::uint32_t i = first; i < first + count; ++i)
    for (const Vec3& v : tris_[i]) node.radius = std::max(node.radius, (v - node.centre).norm());
  constexpr std::uint32_t kLeaf = 8;
  if (count <= kLeaf) {
    nodes_[id] = node;
    return;
  }
  // Median split along the longest axis of the centroids; children sit side by side.
  int axis = 0;
  centroids.extent().maxCoeff(&axis);
  const std::uint32_t half = count / 2;
  const auto key = [axis](const std::array<Vec3, 3>& t) { return t[0][axis] + t[1][axis] + t[2][axis]; };
  std::nth_element(tris_.begin() + first, tris_.begin() + first + half,
                   tris_.begin() + first + count,
                   [&](const auto& a, const auto& b) { return key(a) < key(b); });
  node.count = 0;
  node.left = static_cast<std::uint32_t>(nodes_.size());
  nodes_.resize(nodes_.size() + 2);
  nodes_[id] = node;
  build(node.left, first, half);
  build(node.left + 1, first + half, count - half);
}

double WindingNumber::at(const Vec3& p) const {
  if (tris_.empty()) return 0.0;
  double sum = 0.0;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    const Vec3 d = n.centre - p;
    const double r2 = d.squaredNorm();
    if (r2 > accuracy_ * accuracy_ * n.radius * n.radius) {
      sum += n.normal_area.dot(d) / (r2 * std::sqrt(r2));
    } else if (n.count > 0) {
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i)
        sum += triangle_solid_angle(p, tris_[i][0], tris_[i][1], tris_[i][2]);
    } else {
      stack[top++] = n.left;
      stack[top++] = n.left + 1;
    }
  }
  return sum / (4.0 * kPi);
}

}  // namespace sightline
