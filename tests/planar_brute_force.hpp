#pragma once
// Independent planar coverage check for tests: boundary points every `step` metres (off the
// piece midpoints), each tested against every guard with plain range / incidence arithmetic,
// an angle test for a sector, and a crossing test against every wall. Shares nothing with the
// planar kernel (no grid, no pieces).
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "core/planar/guards.hpp"
#include "core/planar/polygon.hpp"

namespace sightline::test {

// Does v see boundary point c on wall `edge`? With fov_deg, only within fov / 2 of heading_deg.
inline bool brute_sees(const PlanarWorkspace& ws, const SensorConstraints& sc, std::uint32_t edge,
                       const Vec2& c, const Vec2& v, std::optional<double> fov_deg = {},
                       double heading_deg = 0.0) {
  const Vec2 d = v - c;
  const double dist = d.norm();
  if (dist > sc.max_range || dist < sc.min_range) return false;
  const double cosang = ws.edges()[edge].normal.dot(d) / dist;
  if (!(cosang > 0) || cosang < std::cos(deg_to_rad(sc.max_incidence_deg))) return false;
  if (fov_deg) {
    const double h = deg_to_rad(heading_deg);
    const double cos_off = std::clamp(-d.dot(Vec2(std::cos(h), std::sin(h))) / dist, -1.0, 1.0);
    if (rad_to_deg(std::acos(cos_off)) > 0.5 * *fov_deg) return false;
  }
  for (std::uint32_t i = 0; i < ws.edges().size(); ++i) {
    if (i == edge) continue;
    const Vec2 a = ws.vertices()[ws.edges()[i].a], b = ws.vertices()[ws.edges()[i].b];
    const double d1 = cross2(b - a, c - a), d2 = cross2(b - a, v - a);
    const double d3 = cross2(v - c, a - c), d4 = cross2(v - c, b - c);
    if (d1 * d2 < 0 && d3 * d4 < 0) return false;
  }
  return true;
}

// Fraction of the inspected boundary seen by some guard, from points every `step` metres.
// With fov_deg, each guard sees only its sector (its heading_deg).
inline double brute_coverage(const PlanarWorkspace& ws, const SensorConstraints& sc,
                             const std::vector<PlanarGuard>& guards, double step,
                             std::optional<double> fov_deg = {}) {
  double seen = 0, total = 0;
  for (std::uint32_t e = 0; e < ws.edges().size(); ++e) {
    const PlanarEdge& edge = ws.edges()[e];
    if (!edge.inspect) continue;
    const int n = std::max(1, static_cast<int>(std::ceil(edge.length / step)));
    for (int k = 0; k < n; ++k) {
      const double t = (k + 0.37) / n;  // off the piece midpoints on purpose
      const Vec2 c = ws.vertices()[edge.a] + t * (ws.vertices()[edge.b] - ws.vertices()[edge.a]);
      total += edge.length / n;
      for (const auto& g : guards)
        if (brute_sees(ws, sc, e, c, g.position, fov_deg, g.heading_deg)) {
          seen += edge.length / n;
          break;
        }
    }
  }
  return seen / total;
}

}  // namespace sightline::test
