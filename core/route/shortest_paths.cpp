#include "core/route/shortest_paths.hpp"

#include <algorithm>
#include <chrono>
#include <unordered_set>
#include <utility>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace sightline {
namespace {

constexpr std::uint32_t kNoNode = UINT32_MAX;

// A binary min-heap of ids keyed by a distance array, with decrease-key: every id is in the
// heap at most once, so a run does O(ids) pops instead of O(edges). Reusable: clear() empties
// it in time proportional to what is left in it.
class IdHeap {
 public:
  explicit IdHeap(const std::vector<double>& key) : key_(&key) {}
  void reserve(std::size_t ids) {
    if (pos_.size() < ids) pos_.resize(ids, kAbsent);
  }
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
  void clear() {
    for (std::uint32_t v : heap_) pos_[v] = kAbsent;
    heap_.clear();
  }

 private:
  static constexpr std::uint32_t kAbsent = UINT32_MAX;
  // Ties broken by id, so runs are deterministic.
  bool less(std::uint32_t a, std::uint32_t b) const {
    const std::vector<double>& key = *key_;
    return key[a] < key[b] || (key[a] == key[b] && a < b);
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
  const std::vector<double>* key_;
  std::vector<std::uint32_t> pos_;
  std::vector<std::uint32_t> heap_;
};

// Dijkstra state over `ids` ids, reset in time proportional to what a run touched (a nearest-
// terminal run touches a small part of the roadmap).
struct Search {
  std::vector<double> dist;
  std::vector<std::uint32_t> pred;
  std::vector<std::uint8_t> settled;
  std::vector<std::uint32_t> touched;
  IdHeap heap{dist};

  explicit Search(std::size_t ids) : dist(ids, kInf), pred(ids, kNoNode), settled(ids, 0) {
    heap.reserve(ids);
  }
  Search(const Search&) = delete;
  Search& operator=(const Search&) = delete;
  void reach(std::uint32_t v, double d, std::uint32_t from) {
    if (dist[v] == kInf) touched.push_back(v);
    dist[v] = d;
    pred[v] = from;
    heap.push_or_decrease(v);
  }
  void reset() {
    for (std::uint32_t v : touched) {
      dist[v] = kInf;
      pred[v] = kNoNode;
      settled[v] = 0;
    }
    touched.clear();
    heap.clear();
  }
};

// What one nearest-terminal run found: the terminals it settled in order, their distances and
// the roadmap paths to them (from the run's terminal), flattened.
struct Run {
  std::vector<std::uint32_t> terminal;
  std::vector<double> length;
  std::vector<std::size_t> offset{0};
  std::vector<std::uint32_t> nodes;
  double radius = kInf;  // every terminal it did not settle is at least this far
  bool found(std::uint32_t t) const {
    return std::find(terminal.begin(), terminal.end(), t) != terminal.end();
  }
};

std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

class ShortestPathsBuilder {
 public:
  ShortestPathsBuilder(const Roadmap& roadmap, const ShortestPathOptions& options,
                       ShortestPaths& sp)
      : roadmap_(roadmap), options_(options), sp_(sp) {}

  void run() {
    sp_.terminal_node.push_back(Roadmap::start_node());
    sp_.terminal_guard.push_back(-1);
    for (std::size_t g = 0; g < roadmap_.guard_count; ++g) {
      if (!roadmap_.guard_reachable[g]) continue;
      sp_.terminal_node.push_back(Roadmap::guard_node(g));
      sp_.terminal_guard.push_back(static_cast<std::int64_t>(g));
    }
    n_ = sp_.terminal_node.size();
    sp_.n = n_;
    sp_.distance.assign(n_ * n_, 0.0);
    sp_.via.assign(n_ * n_, ShortestPaths::kNoLeg);
    terminal_of_.assign(roadmap_.node_count(), kNoNode);
    for (std::size_t i = 0; i < n_; ++i)
      terminal_of_[sp_.terminal_node[i]] = static_cast<std::uint32_t>(i);
    want_ = n_ <= options_.all_pairs_up_to ? n_ - 1 : std::min(options_.nearest, n_ - 1);
    sp_.exact = want_ == n_ - 1;

    nearest_runs();
    nearest_legs();
    if (sp_.exact) {
      // Every pair is a leg: the matrix is the legs' exact lengths (no chain can be shorter).
      for (std::uint32_t k = 0; k < sp_.leg_from.size(); ++k) {
        const std::size_t a = sp_.leg_from[k], b = sp_.leg_to[k];
        sp_.distance[a * n_ + b] = sp_.distance[b * n_ + a] = leg_length_[k];
        sp_.via[a * n_ + b] = sp_.via[b * n_ + a] = k;
      }
      sp_.lower = sp_.distance;
      return;
    }
    voronoi_legs();
    chain_legs();
    lower_bounds();
  }

 private:
  // From every terminal, Dijkstra over the roadmap until want_ other terminals are settled.
  void nearest_runs() {
    runs_.resize(n_);
    const std::size_t nodes = roadmap_.node_count();
    parallel_for_ranges(n_, 8, [&](std::size_t begin, std::size_t end) {
      Search s(nodes);
      for (std::size_t i = begin; i < end; ++i) {
        Run& run = runs_[i];
        const std::uint32_t source = sp_.terminal_node[i];
        s.reach(source, 0.0, kNoNode);
        while (!s.heap.empty() && run.terminal.size() < want_) {
          const std::uint32_t v = s.heap.pop();
          const double d = s.dist[v];
          s.settled[v] = 1;
          const std::uint32_t t = terminal_of_[v];
          if (t != kNoNode && t != i) {
            run.terminal.push_back(t);
            run.length.push_back(d);
            if (run.terminal.size() == want_) {
              run.radius = d;
              break;
            }
          }
          for (std::uint32_t e = roadmap_.offsets[v]; e < roadmap_.offsets[v + 1]; ++e) {
            const std::uint32_t u = roadmap_.adjacency[e];
            const double nd = d + roadmap_.weights[e];
            if (!s.settled[u] && nd < s.dist[u]) s.reach(u, nd, v);
          }
        }
        // Paths in the run's direction: from its terminal to each one found.
        std::vector<std::uint32_t> back;
        for (const std::uint32_t t : run.terminal) {
          back.clear();
          for (std::uint32_t v = sp_.terminal_node[t]; v != kNoNode; v = s.pred[v])
            back.push_back(v);
          run.nodes.insert(run.nodes.end(), back.rbegin(), back.rend());
          run.offset.push_back(run.nodes.size());
        }
        s.reset();
      }
    });
  }

  void add_leg(std::uint32_t a, std::uint32_t b, double length, const std::uint32_t* first,
               const std::uint32_t* last, bool forward) {
    sp_.leg_from.push_back(a);
    sp_.leg_to.push_back(b);
    leg_length_.push_back(length);
    if (forward)
      sp_.leg_nodes.insert(sp_.leg_nodes.end(), first, last);
    else
      sp_.leg_nodes.insert(sp_.leg_nodes.end(), std::reverse_iterator(last),
                           std::reverse_iterator(first));
    sp_.leg_offset.push_back(sp_.leg_nodes.size());
  }

  // Each pair some run settled, once: from the lower terminal's run when it found the pair
  // (so the exact case gives every entry from the run of min(i, j)), else from the other's.
  void nearest_legs() {
    for (std::uint32_t i = 0; i < n_; ++i) {
      const Run& run = runs_[i];
      for (std::size_t k = 0; k < run.terminal.size(); ++k) {
        const std::uint32_t j = run.terminal[k];
        if (j < i && runs_[j].found(i)) continue;
        const std::uint32_t* first = run.nodes.data() + run.offset[k];
        const std::uint32_t* last = run.nodes.data() + run.offset[k + 1];
        if (i < j)
          add_leg(i, j, run.length[k], first, last, true);
        else
          add_leg(j, i, run.length[k], first, last, false);
        exact_pairs_.insert(pair_key(i, j));
      }
    }
    sp_.nearest_legs = sp_.leg_from.size();
  }

  // One search from all terminals at once labels every node with its nearest terminal; a
  // roadmap edge between two labels gives a leg between their terminals (the shortest such per
  // pair), through that edge. Pairs already joined by a nearest-terminal leg keep that.
  void voronoi_legs() {
    const std::size_t nodes = roadmap_.node_count();
    Search s(nodes);
    std::vector<std::uint32_t> base(nodes, kNoNode);
    for (std::uint32_t t = 0; t < n_; ++t) {
      s.reach(sp_.terminal_node[t], 0.0, kNoNode);
      base[sp_.terminal_node[t]] = t;
    }
    while (!s.heap.empty()) {
      const std::uint32_t v = s.heap.pop();
      s.settled[v] = 1;
      for (std::uint32_t e = roadmap_.offsets[v]; e < roadmap_.offsets[v + 1]; ++e) {
        const std::uint32_t u = roadmap_.adjacency[e];
        const double nd = s.dist[v] + roadmap_.weights[e];
        if (!s.settled[u] && nd < s.dist[u]) {
          s.reach(u, nd, v);
          base[u] = base[v];
        }
      }
    }
    struct Bridge {
      std::uint64_t key;
      double length;
      std::uint32_t v, u;  // the edge, v < u
    };
    std::vector<Bridge> bridges;
    for (std::uint32_t v = 0; v < nodes; ++v) {
      if (base[v] == kNoNode) continue;
      for (std::uint32_t e = roadmap_.offsets[v]; e < roadmap_.offsets[v + 1]; ++e) {
        const std::uint32_t u = roadmap_.adjacency[e];
        if (u <= v || base[u] == kNoNode || base[u] == base[v]) continue;
        const std::uint64_t key = pair_key(base[v], base[u]);
        if (exact_pairs_.count(key)) continue;
        bridges.push_back({key, s.dist[v] + roadmap_.weights[e] + s.dist[u], v, u});
      }
    }
    std::sort(bridges.begin(), bridges.end(), [](const Bridge& x, const Bridge& y) {
      if (x.key != y.key) return x.key < y.key;
      if (x.length != y.length) return x.length < y.length;
      return x.v != y.v ? x.v < y.v : x.u < y.u;
    });
    std::vector<std::uint32_t> path;
    for (std::size_t k = 0; k < bridges.size(); ++k) {
      if (k > 0 && bridges[k].key == bridges[k - 1].key) continue;
      const Bridge& b = bridges[k];
      // base[v]'s terminal ... v, u ... base[u]'s terminal.
      path.clear();
      for (std::uint32_t w = b.v; w != kNoNode; w = s.pred[w]) path.push_back(w);
      std::reverse(path.begin(), path.end());
      for (std::uint32_t w = b.u; w != kNoNode; w = s.pred[w]) path.push_back(w);
      const std::uint32_t a = base[b.v], c = base[b.u];
      add_leg(std::min(a, c), std::max(a, c), b.length, path.data(), path.data() + path.size(),
              a < c);
    }
    sp_.voronoi_legs = sp_.leg_from.size() - sp_.nearest_legs;
  }

  // Dijkstra over the leg graph from every terminal: each entry is its shortest chain of legs.
  void chain_legs() {
    // Adjacency of the leg graph in a fixed order: by terminal, then neighbour, then leg.
    struct Arc {
      std::uint32_t to, leg;
    };
    std::vector<std::vector<Arc>> arcs(n_);
    for (std::uint32_t k = 0; k < sp_.leg_from.size(); ++k) {
      arcs[sp_.leg_from[k]].push_back({sp_.leg_to[k], k});
      arcs[sp_.leg_to[k]].push_back({sp_.leg_from[k], k});
    }
    for (auto& list : arcs)
      std::sort(list.begin(), list.end(), [](const Arc& x, const Arc& y) {
        return x.to != y.to ? x.to < y.to : x.leg < y.leg;
      });
    parallel_for_ranges(n_, 8, [&](std::size_t begin, std::size_t end) {
      Search s(n_);
      for (std::size_t i = begin; i < end; ++i) {
        s.reach(static_cast<std::uint32_t>(i), 0.0, ShortestPaths::kNoLeg);
        while (!s.heap.empty()) {
          const std::uint32_t v = s.heap.pop();
          s.settled[v] = 1;
          for (const Arc& a : arcs[v]) {
            const double nd = s.dist[v] + leg_length_[a.leg];
            if (!s.settled[a.to] && nd < s.dist[a.to]) s.reach(a.to, nd, a.leg);
          }
        }
        for (std::size_t j = 0; j < n_; ++j) {
          if (j > i) sp_.distance[i * n_ + j] = s.dist[j];
          sp_.via[i * n_ + j] = s.pred[j];
        }
        s.reset();
      }
    });
    for (std::size_t i = 0; i < n_; ++i)
      for (std::size_t j = 0; j < i; ++j) sp_.distance[i * n_ + j] = sp_.distance[j * n_ + i];
  }

  void lower_bounds() {
    sp_.lower.assign(n_ * n_, 0.0);
    const auto& nodes = roadmap_.nodes;
    for (std::size_t i = 0; i < n_; ++i)
      for (std::size_t j = 0; j < n_; ++j) {
        if (i == j) continue;
        // Roadmap edges are straight; a pair without a nearest-terminal leg was settled by
        // neither run, so it is at least as far as both runs reached.
        const double straight = (nodes[sp_.terminal_node[i]] - nodes[sp_.terminal_node[j]]).norm();
        sp_.lower[i * n_ + j] = std::min(sp_.distance[i * n_ + j],
                                         std::max({straight, runs_[i].radius, runs_[j].radius}));
      }
    // A nearest-terminal leg is exact, and so is the entry (no chain is shorter).
    for (std::size_t k = 0; k < sp_.nearest_legs; ++k) {
      const std::size_t a = sp_.leg_from[k], b = sp_.leg_to[k];
      sp_.lower[a * n_ + b] = sp_.lower[b * n_ + a] = sp_.distance[a * n_ + b];
    }
  }

  const Roadmap& roadmap_;
  const ShortestPathOptions& options_;
  ShortestPaths& sp_;
  std::size_t n_ = 0;
  std::size_t want_ = 0;
  std::vector<std::uint32_t> terminal_of_;  // per roadmap node: its terminal, or kNoNode
  std::vector<Run> runs_;
  std::vector<double> leg_length_;
  std::unordered_set<std::uint64_t> exact_pairs_;  // pair_key of each nearest-terminal leg
};

}  // namespace

ShortestPaths compute_shortest_paths(const Roadmap& roadmap, const ShortestPathOptions& options) {
  if (options.nearest < 1) throw ParameterError("nearest", "must be >= 1");
  const auto t0 = std::chrono::steady_clock::now();
  ShortestPaths sp;
  ShortestPathsBuilder(roadmap, options, sp).run();
  sp.compute_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return sp;
}

std::vector<std::uint32_t> ShortestPaths::node_path(std::size_t i, std::size_t j) const {
  if (i == j) return {terminal_node[i]};
  const std::size_t lo = std::min(i, j), hi = std::max(i, j);
  // Walk back from hi to lo along lo's tree (the run that produced the distance), leg by leg.
  std::vector<std::uint32_t> path{terminal_node[hi]};
  std::size_t v = hi;
  while (v != lo) {
    const std::uint32_t leg = via[lo * n + v];
    if (leg == kNoLeg) return {};  // cannot happen for terminals; defensive
    const std::size_t first = leg_offset[leg], last = leg_offset[leg + 1];
    if (leg_to[leg] == v) {
      for (std::size_t k = last - 1; k-- > first;) path.push_back(leg_nodes[k]);
      v = leg_from[leg];
    } else {
      for (std::size_t k = first + 1; k < last; ++k) path.push_back(leg_nodes[k]);
      v = leg_to[leg];
    }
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
