#include "core/shortest_paths.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <queue>
#include <utility>

#include "core/parallel.hpp"

namespace sightline {

ShortestPaths compute_shortest_paths(const Roadmap& roadmap) {
  const auto t0 = std::chrono::steady_clock::now();
  ShortestPaths sp;
  sp.terminal_node.push_back(Roadmap::start_node());
  sp.terminal_guard.push_back(-1);
  for (std::size_t g = 0; g < roadmap.guard_count; ++g) {
    if (!roadmap.guard_reachable[g]) continue;
    sp.terminal_node.push_back(Roadmap::guard_node(g));
    sp.terminal_guard.push_back(static_cast<std::int64_t>(g));
  }
  const std::size_t n = sp.terminal_node.size();
  const std::size_t nodes = roadmap.node_count();
  sp.n = n;
  sp.distance.assign(n * n, 0.0);
  sp.predecessor.resize(n);

  // terminal_of[v]: the terminal index at node v, or n when v is not a terminal.
  std::vector<std::uint32_t> terminal_of(nodes, static_cast<std::uint32_t>(n));
  for (std::size_t i = 0; i < n; ++i) terminal_of[sp.terminal_node[i]] = static_cast<std::uint32_t>(i);

  parallel_for(n, [&](std::size_t i) {
    // Each run fills row i for j > i only; the lower triangle is mirrored afterwards.
    std::vector<double> dist(nodes, kInf);
    std::vector<std::uint32_t>& pred = sp.predecessor[i];
    pred.assign(nodes, ShortestPaths::kNoNode);
    std::vector<std::uint8_t> settled(nodes, 0);
    using Item = std::pair<double, std::uint32_t>;
    // Ties broken by node id through the pair ordering; runs are sequential anyway.
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    const std::uint32_t source = sp.terminal_node[i];
    dist[source] = 0.0;
    heap.emplace(0.0, source);
    std::size_t remaining = n - 1 - i;  // terminals j > i still to settle
    while (!heap.empty() && remaining > 0) {
      const auto [d, v] = heap.top();
      heap.pop();
      if (settled[v]) continue;
      settled[v] = 1;
      if (terminal_of[v] < n && terminal_of[v] > i) --remaining;
      for (std::uint32_t e = roadmap.offsets[v]; e < roadmap.offsets[v + 1]; ++e) {
        const std::uint32_t u = roadmap.adjacency[e];
        const double nd = d + roadmap.weights[e];
        if (nd < dist[u]) {
          dist[u] = nd;
          pred[u] = v;
          heap.emplace(nd, u);
        }
      }
    }
    // Reachable guards share the start's component, so every terminal is settled (finite).
    for (std::size_t j = i + 1; j < n; ++j) sp.distance[i * n + j] = dist[sp.terminal_node[j]];
  });
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < i; ++j) sp.distance[i * n + j] = sp.distance[j * n + i];

  sp.compute_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return sp;
}

std::vector<std::uint32_t> ShortestPaths::node_path(std::size_t i, std::size_t j) const {
  const std::size_t lo = std::min(i, j), hi = std::max(i, j);
  std::vector<std::uint32_t> path;
  // Walk back from hi's node to lo's along lo's tree (the run that produced the distance).
  std::uint32_t v = terminal_node[hi];
  path.push_back(v);
  const auto& pred = predecessor[lo];
  while (v != terminal_node[lo]) {
    v = pred[v];
    if (v == kNoNode) return {};  // cannot happen for terminals; defensive
    path.push_back(v);
  }
  // path runs hi -> lo; the caller asked for i -> j.
  if (i == lo) std::reverse(path.begin(), path.end());
  return path;
}

std::vector<Vec3> ShortestPaths::polyline(const Roadmap& roadmap, std::size_t i,
                                          std::size_t j) const {
  std::vector<Vec3> out;
  for (std::uint32_t v : node_path(i, j)) out.push_back(roadmap.nodes[v]);
  return out;
}

}  // namespace sightline
