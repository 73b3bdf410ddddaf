#include "core/planar/roadmap.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <sstream>

#include "core/error.hpp"
#include "core/math.hpp"
#include "core/parallel.hpp"

namespace sightline {

namespace {

constexpr std::uint32_t kNoVertex = UINT32_MAX;

// Where the corner node of reflex vertex v goes for clearance c (c > 0).
Vec2 pushed_corner(const PlanarWorkspace& ws, std::uint32_t v, double c) {
  const Vec2& w = ws.vertices()[v];
  const Vec2 u1 = (ws.vertices()[ws.next(v)] - w).normalized();
  const Vec2 u2 = (ws.vertices()[ws.prev(v)] - w).normalized();
  // At a reflex vertex the free side contains -(u1 + u2): the bisector points away from the
  // obstacle's convex wedge. Half the free angle is theta/2, with sin(theta/2) = sin(alpha/2)
  // for the obstacle's angle alpha = 2*pi - theta.
  Vec2 bis = -(u1 + u2);
  if (bis.squaredNorm() < 1e-24) bis = Vec2(-u1.y(), u1.x());  // straight: the left normal
  bis.normalize();
  const double half = 0.5 * std::acos(std::clamp(u1.dot(u2), -1.0, 1.0));  // alpha / 2
  const double push = std::min(c / std::max(std::sin(half), 1e-12), 4.0 * c);
  // A hair more than needed, so edges along the offset lines pass the >= c test.
  return w + push * (1.0 + 1e-9) * bis;
}

}  // namespace

PlanarRoadmap build_planar_roadmap(const PlanarScene& scene, std::span<const Vec2> terminals,
                                   const PlanarRoadmapOptions& options) {
  const double c = options.clearance;
  if (!std::isfinite(c) || c < 0.0)
    throw ParameterError("clearance", "must be a finite number of metres >= 0");
  const PlanarWorkspace& ws = scene.workspace();
  PlanarRoadmap rm;
  rm.terminal_count = terminals.size();
  for (std::size_t i = 0; i < terminals.size(); ++i) {
    if (!scene.is_free(terminals[i], c)) {
      std::ostringstream s;
      s << "terminal " << i << " at (" << terminals[i].x() << ", " << terminals[i].y()
        << ") is outside the free region or closer than the clearance to a wall";
      throw ParameterError("terminal", s.str());
    }
    rm.nodes.push_back(terminals[i]);
  }
  for (std::uint32_t v : ws.reflex_vertices()) {
    if (c > 0.0) {
      const Vec2 p = pushed_corner(ws, v, c);
      if (!scene.is_free(p, c * (1.0 - 1e-9))) continue;
      rm.nodes.push_back(p);
    } else {
      rm.nodes.push_back(ws.vertices()[v]);
    }
    rm.corner_vertex.push_back(v);
  }
  const std::size_t n = rm.nodes.size();
  // Row i tests pairs (i, j > i); rows are independent, so the result is thread-count free.
  std::vector<std::vector<std::uint32_t>> linked(n);
  parallel_for(n, [&](std::size_t i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec2& p = rm.nodes[i];
      const Vec2& q = rm.nodes[j];
      if (!scene.segment_free(p, q)) continue;
      if (c > 0.0 && !scene.grid().keeps_clearance(ws, p, q, c * (1.0 - 1e-9))) continue;
      linked[i].push_back(static_cast<std::uint32_t>(j));
    }
  });
  rm.adjacency.assign(n, {});
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t j : linked[i]) {
      const double w = (rm.nodes[i] - rm.nodes[j]).norm();
      rm.adjacency[i].emplace_back(j, w);
      rm.adjacency[j].emplace_back(static_cast<std::uint32_t>(i), w);
      ++rm.edge_count;
    }
  return rm;
}

PlanarDistances planar_shortest_paths(const PlanarRoadmap& rm) {
  PlanarDistances out;
  const std::size_t t = rm.terminal_count;
  const std::size_t n = rm.nodes.size();
  out.n = t;
  out.matrix.assign(t * t, kInf);
  out.pred.assign(t, {});
  parallel_for(t, [&](std::size_t s) {
    std::vector<double> dist(n, kInf);
    std::vector<std::uint32_t>& pred = out.pred[s];
    pred.assign(n, kNoVertex);
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    dist[s] = 0.0;
    heap.emplace(0.0, static_cast<std::uint32_t>(s));
    while (!heap.empty()) {
      const auto [d, u] = heap.top();
      heap.pop();
      if (d > dist[u]) continue;
      for (const auto& [v, w] : rm.adjacency[u]) {
        const double nd = d + w;
        // Ties keep the first-found predecessor; adjacency order is fixed, so paths are too.
        if (nd < dist[v]) {
          dist[v] = nd;
          pred[v] = u;
          heap.emplace(nd, v);
        }
      }
    }
    for (std::size_t j = 0; j < t; ++j) out.matrix[s * t + j] = dist[j];
  });
  return out;
}

bool PlanarDistances::connected() const {
  return std::all_of(matrix.begin(), matrix.end(), [](double d) { return std::isfinite(d); });
}

std::vector<Vec2> PlanarDistances::path(const PlanarRoadmap& rm, std::size_t i,
                                        std::size_t j) const {
  std::vector<Vec2> out;
  if (i >= n || j >= n || !std::isfinite(at(i, j))) return out;
  const auto& pr = pred[i];
  for (std::uint32_t v = static_cast<std::uint32_t>(j);; v = pr[v]) {
    out.push_back(rm.nodes[v]);
    if (v == i) break;
  }
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace sightline
