#include "core/route/shortest_paths.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <utility>

#include "core/parallel.hpp"

namespace sightline {
namespace {

// A binary min-heap of node ids keyed by a distance array, with decrease-key: every node is in
// the heap at most once, so a run does O(nodes) pops instead of O(edges).
class NodeHeap {
 public:
  NodeHeap(const std::vector<double>& key, std::size_t nodes)
      : key_(key), pos_(nodes, kAbsent) {}
  bool empty() const { return heap_.empty(); }
  void push_or_decrease(std::uint32_t v) {
    if (pos_[v] == kAbsent) {
      pos_[v] = static_cast<std::uint32_t>(heap_.size());
      heap_.push_back(v);
    }
    up(pos_[v]);
  }
  std::uint32_t pop() {
    const std::uint32_t top = heap_.front();
    pos_[top] = kAbsent;
    heap_.front() = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) {
      pos_[heap_.front()] = 0;
      down(0);
    }
    return top;
  }

 private:
  static constexpr std::uint32_t kAbsent = UINT32_MAX;
  // Ties broken by node id, so runs are deterministic.
  bool less(std::uint32_t a, std::uint32_t b) const {
    return key_[a] < key_[b] || (key_[a] == key_[b] && a < b);
  }
  void place(std::size_t i, std::uint32_t v) {
    heap_[i] = v;
    pos_[v] = static_cast<std::uint32_t>(i);
  }
  void up(std::size_t i) {
    const std::uint32_t v = heap_[i];
    while (i > 0) {
      const std::size_t parent = (i - 1) / 2;
      if (!less(v, heap_[parent])) break;
      place(i, heap_[parent]);
      i = parent;
    }
    place(i, v);
  }
  void down(std::size_t i) {
    const std::uint32_t v = heap_[i];
    const std::size_t n = heap_.size();
    for (;;) {
      std::size_t child = 2 * i + 1;
      if (child >= n) break;
      if (child + 1 < n && less(heap_[child + 1], heap_[child])) ++child;
      if (!less(heap_[child], v)) break;
      place(i, heap_[child]);
      i = child;
    }
    place(i, v);
  }
  const std::vector<double>& key_;
  std::vector<std::uint32_t> pos_;
  std::vector<std::uint32_t> heap_;
};

}  // namespace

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
    NodeHeap heap(dist, nodes);
    const std::uint32_t source = sp.terminal_node[i];
    dist[source] = 0.0;
    heap.push_or_decrease(source);
    std::size_t remaining = n - 1 - i;  // terminals j > i still to settle
    while (!heap.empty() && remaining > 0) {
      const std::uint32_t v = heap.pop();
      const double d = dist[v];
      settled[v] = 1;
      if (terminal_of[v] < n && terminal_of[v] > i) --remaining;
      for (std::uint32_t e = roadmap.offsets[v]; e < roadmap.offsets[v + 1]; ++e) {
        const std::uint32_t u = roadmap.adjacency[e];
        const double nd = d + roadmap.weights[e];
        if (!settled[u] && nd < dist[u]) {
          dist[u] = nd;
          pred[u] = v;
          heap.push_or_decrease(u);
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
