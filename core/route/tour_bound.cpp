#include "core/route/tour_bound.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace sightline {

namespace {

class OneTree {
 public:
  OneTree(const DistanceMatrix& d, bool closed, std::size_t start)
      : d_(d),
        n_(d.size()),
        closed_(closed),
        start_(start),
        key_(n_),
        parent_(n_, 0),
        free_pi_(n_) {}

  // Cheapest (constrained) 1-tree under penalties pi, minus 2*sum(pi); fills degree.
  double evaluate(const std::vector<double>& pi, std::vector<int>& degree) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    std::fill(degree.begin(), degree.end(), 0);
    // Prim on the real nodes (all of them for an open path, all but node 0 for a closed tour).
    // Attached nodes get an infinite penalty and key, so both inner loops run branch-free over
    // contiguous arrays (this is the hot loop of the whole tour step).
    std::copy(pi.begin(), pi.end(), free_pi_.begin());
    std::fill(key_.begin(), key_.end(), inf);
    std::size_t u = closed_ ? 1 : 0;
    if (closed_) free_pi_[0] = inf;
    free_pi_[u] = inf;
    const std::size_t tree_nodes = closed_ ? n_ - 1 : n_;
    double tree = 0.0;
    for (std::size_t added = 1; added < tree_nodes; ++added) {
      const double* du = d_.row(u);
      const double pu = pi[u];
      double* key = key_.data();
      std::size_t* parent = parent_.data();
      const double* fp = free_pi_.data();
      std::size_t best = 0;
      double best_key = inf;
      for (std::size_t v = 0; v < n_; ++v) {
        const double c = du[v] + pu + fp[v];
        const bool better = c < key[v];
        const double k = better ? c : key[v];
        key[v] = k;
        parent[v] = better ? u : parent[v];
        const bool lowest = k < best_key;
        best_key = lowest ? k : best_key;
        best = lowest ? v : best;
      }
      u = best;
      free_pi_[u] = inf;
      key_[u] = inf;
      tree += best_key;
      ++degree[u];
      ++degree[parent_[u]];
    }
    double extra = 0.0;
    if (closed_) {
      // The two cheapest edges at the special node 0.
      double c1 = std::numeric_limits<double>::infinity(), c2 = c1;
      std::size_t v1 = 1, v2 = 1;
      for (std::size_t v = 1; v < n_; ++v) {
        const double c = d_.d(0, v) + pi[0] + pi[v];
        if (c < c1) {
          c2 = c1;
          v2 = v1;
          c1 = c;
          v1 = v;
        } else if (c < c2) {
          c2 = c;
          v2 = v;
        }
      }
      extra = c1 + c2;
      degree[0] += 2;
      ++degree[v1];
      ++degree[v2];
    } else {
      // Dummy edges: the frozen one to the start, and the cheapest to any other node.
      std::size_t v_min = start_ == 0 ? 1 : 0;
      for (std::size_t v = 0; v < n_; ++v) {
        if (v != start_ && pi[v] < pi[v_min]) v_min = v;
      }
      extra = pi[start_] + pi[v_min];
      ++degree[start_];
      ++degree[v_min];
    }
    double sum_pi = 0.0;
    for (const double p : pi) sum_pi += p;
    return tree + extra - 2.0 * sum_pi;
  }

 private:
  const DistanceMatrix& d_;
  std::size_t n_;
  bool closed_;
  std::size_t start_;
  std::vector<double> key_;
  std::vector<std::size_t> parent_;
  std::vector<double> free_pi_;
};

}  // namespace

double held_karp_bound(const DistanceMatrix& d, const BoundOptions& options) {
  const std::size_t n = d.size();
  if (!options.closed && n > 0 && options.start >= n) {
    throw ParameterError("start", "node " + std::to_string(options.start) + " out of range for " +
                                      std::to_string(n) + " nodes");
  }
  if (n <= 1) return 0.0;
  if (options.closed && n == 2) return 2.0 * d.d(0, 1);
  if (options.closed && n == 3) return d.d(0, 1) + d.d(1, 2) + d.d(2, 0);
  if (!options.closed && n == 2) return d.d(0, 1);

  OneTree one_tree(d, options.closed, options.start);
  std::vector<double> pi(n, 0.0);
  std::vector<int> degree(n, 0);
  std::vector<double> direction(n, 0.0);
  double best = -std::numeric_limits<double>::infinity();
  // Step size lambda * (UB - best) / |g|^2 (Polyak's rule), lambda halved whenever the bound has
  // not improved for `period` iterations; stop once lambda is tiny. On random Euclidean
  // instances this reaches the plateau in a few hundred iterations for n = 1000.
  double lambda = 1.0;
  const std::size_t period = 10;
  std::size_t stall = 0;
  for (std::size_t it = 0; it < options.max_iterations; ++it) {
    const double w = one_tree.evaluate(pi, degree);
    if (w > best + 1e-9 * std::abs(w)) {
      stall = 0;
    } else if (++stall >= period) {
      lambda *= 0.5;
      stall = 0;
    }
    best = std::max(best, w);
    double norm = 0.0;
    for (std::size_t v = 0; v < n; ++v) {
      // Blend in the previous direction to damp zig-zagging between iterates.
      const double g = static_cast<double>(degree[v] - 2);
      direction[v] = 0.7 * g + 0.3 * direction[v];
      norm += direction[v] * direction[v];
    }
    if (norm == 0.0) break;  // all degrees 2: the 1-tree is an optimal tour
    // Without an upper bound, aim a little above the current bound.
    const double target =
        std::isfinite(options.upper_bound) ? options.upper_bound : std::abs(best) * 1.05 + 1e-12;
    // Measured from the best bound so far: a bad iterate must not enlarge the next step.
    const double gap = target - best;
    if (gap <= 0.0 || lambda < 1e-3) break;
    const double t = lambda * gap / norm;
    for (std::size_t v = 0; v < n; ++v) pi[v] += t * direction[v];
    if (options.stop.expired()) break;
  }
  return best;
}

}  // namespace sightline
