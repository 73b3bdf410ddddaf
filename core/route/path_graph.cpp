#include "core/route/path_graph.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <tuple>

#include "core/error.hpp"

namespace sightline {

PathGraph::PathGraph(std::span<const Vec3> path, double merge) {
  if (path.empty()) throw ParameterError("path", "is empty");
  if (!(merge >= 0.0)) throw ParameterError("merge", "must be >= 0");
  // Points are merged through a grid of cell `merge`: a point joins a node within `merge` in
  // its own or a neighbouring cell (the path's repeated vertices are exact copies; the
  // tolerance only absorbs rounding in the stored file).
  const double cell = std::max(merge, 1e-12);
  std::map<std::tuple<long long, long long, long long>, std::vector<std::size_t>> grid;
  auto key = [cell](const Vec3& p, int dx, int dy, int dz) {
    return std::make_tuple(static_cast<long long>(std::floor(p.x() / cell)) + dx,
                           static_cast<long long>(std::floor(p.y() / cell)) + dy,
                           static_cast<long long>(std::floor(p.z() / cell)) + dz);
  };
  point_node_.reserve(path.size());
  for (const Vec3& p : path) {
    std::size_t found = nodes_.size();
    for (int dx = -1; dx <= 1 && found == nodes_.size(); ++dx) {
      for (int dy = -1; dy <= 1 && found == nodes_.size(); ++dy) {
        for (int dz = -1; dz <= 1 && found == nodes_.size(); ++dz) {
          const auto it = grid.find(key(p, dx, dy, dz));
          if (it == grid.end()) continue;
          for (std::size_t n : it->second) {
            if ((nodes_[n] - p).norm() <= merge) {
              found = n;
              break;
            }
          }
        }
      }
    }
    if (found == nodes_.size()) {
      nodes_.push_back(p);
      grid[key(p, 0, 0, 0)].push_back(found);
    }
    point_node_.push_back(found);
  }
  adjacent_.resize(nodes_.size());
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const std::size_t a = point_node_[i], b = point_node_[i + 1];
    if (a == b) continue;
    const double len = (nodes_[a] - nodes_[b]).norm();
    adjacent_[a].emplace_back(b, len);
    adjacent_[b].emplace_back(a, len);
  }
}

void PathGraph::add_edge(std::size_t a, std::size_t b) {
  if (a >= nodes_.size() || b >= nodes_.size())
    throw ParameterError("edge", "names a node outside the graph");
  if (a == b) return;
  const double len = (nodes_[a] - nodes_[b]).norm();
  adjacent_[a].emplace_back(b, len);
  adjacent_[b].emplace_back(a, len);
}

void PathGraph::solve_from(std::span<const std::size_t> sources) {
  const std::size_t n = nodes_.size();
  sources_.assign(sources.begin(), sources.end());
  dist_.assign(sources_.size() * n, kInf);
  parent_.assign(sources_.size() * n, 0);
  hops_.assign(sources_.size() * n, 0);
  using Item = std::pair<double, std::size_t>;
  for (std::size_t s = 0; s < sources_.size(); ++s) {
    if (sources_[s] >= n) throw ParameterError("sources", "names a node outside the graph");
    double* d = &dist_[s * n];
    std::uint32_t* par = &parent_[s * n];
    std::uint32_t* hop = &hops_[s * n];
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    d[sources_[s]] = 0.0;
    par[sources_[s]] = static_cast<std::uint32_t>(sources_[s]);
    queue.emplace(0.0, sources_[s]);
    while (!queue.empty()) {
      const auto [du, u] = queue.top();
      queue.pop();
      if (du > d[u]) continue;
      for (const auto& [v, w] : adjacent_[u]) {
        if (du + w < d[v]) {
          d[v] = du + w;
          par[v] = static_cast<std::uint32_t>(u);
          hop[v] = hop[u] + 1;
          queue.emplace(d[v], v);
        }
      }
    }
  }
}

std::vector<std::size_t> PathGraph::walk(std::size_t s, std::size_t to) const {
  const std::size_t n = nodes_.size();
  std::vector<std::size_t> out;
  if (!std::isfinite(distance(s, to))) return out;
  for (std::size_t v = to;; v = parent_[s * n + v]) {
    out.push_back(v);
    if (v == sources_[s]) break;
  }
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace sightline
