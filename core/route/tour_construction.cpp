#include "core/route/tour_construction.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace sightline {

namespace {

void check_root(const DistanceMatrix& d, std::size_t root) {
  if (root >= d.size()) {
    throw ParameterError("start", "node " + std::to_string(root) + " out of range for " +
                                      std::to_string(d.size()) + " nodes");
  }
}

}  // namespace

std::vector<std::size_t> minimum_spanning_tree(const DistanceMatrix& d, std::size_t root) {
  const std::size_t n = d.size();
  if (n == 0) return {};
  check_root(d, root);
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<std::size_t> parent(n, root);
  std::vector<double> key(n, inf);
  std::vector<char> in_tree(n, 0);
  std::size_t u = root;
  in_tree[u] = 1;
  for (std::size_t added = 1; added < n; ++added) {
    const double* du = d.row(u);
    std::size_t best = n;
    double best_key = inf;
    for (std::size_t v = 0; v < n; ++v) {
      if (in_tree[v]) continue;
      if (du[v] < key[v]) {
        key[v] = du[v];
        parent[v] = u;
      }
      // Strict comparison: the lowest index wins ties, keeping the tree deterministic.
      if (key[v] < best_key || best == n) {
        best_key = key[v];
        best = v;
      }
    }
    u = best;
    in_tree[u] = 1;
  }
  return parent;
}

std::vector<std::size_t> mst_preorder(const DistanceMatrix& d, std::size_t start) {
  const std::size_t n = d.size();
  if (n == 0) return {};
  const std::vector<std::size_t> parent = minimum_spanning_tree(d, start);
  // Children lists in compressed form, each sorted by edge length (then index).
  std::vector<std::size_t> first(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v) {
    if (v != start) ++first[parent[v] + 1];
  }
  for (std::size_t v = 0; v < n; ++v) first[v + 1] += first[v];
  std::vector<std::size_t> children(n > 0 ? n - 1 : 0);
  std::vector<std::size_t> fill(first.begin(), first.end() - 1);
  for (std::size_t v = 0; v < n; ++v) {
    if (v != start) children[fill[parent[v]]++] = v;
  }
  for (std::size_t u = 0; u < n; ++u) {
    std::sort(children.begin() + static_cast<std::ptrdiff_t>(first[u]),
              children.begin() + static_cast<std::ptrdiff_t>(first[u + 1]),
              [&](std::size_t a, std::size_t b) {
                const double da = d.d(u, a);
                const double db = d.d(u, b);
                return da < db || (da == db && a < b);
              });
  }
  // Iterative DFS (explicit stack) so deep trees cannot overflow the call stack.
  std::vector<std::size_t> order;
  order.reserve(n);
  std::vector<std::size_t> stack{start};
  while (!stack.empty()) {
    const std::size_t u = stack.back();
    stack.pop_back();
    order.push_back(u);
    // Push in reverse so the nearest child is visited first.
    for (std::size_t k = first[u + 1]; k > first[u]; --k) stack.push_back(children[k - 1]);
  }
  return order;
}

}  // namespace sightline
