#pragma once
// Initial tour from a minimum spanning tree (the 2-approximation of Danner & Kavraki's tour
// step): build the MST with Prim's algorithm and list the nodes in depth-first pre-order.
// For a metric (triangle inequality) the walk is at most twice the MST, and the MST is shorter
// than both the optimal closed tour and the optimal open path, so the result is within a
// factor 2 of the optimum in both modes.
#include <cstddef>
#include <vector>

#include "core/route/distance_matrix.hpp"

namespace sightline {

// Parent of every node in a minimum spanning tree rooted at `root` (parent[root] == root).
// Prim's algorithm on the dense matrix, O(n^2) time, O(n) memory; ties go to the lower index,
// so the tree is deterministic. Requires root < d.size() (ParameterError otherwise) unless the
// matrix is empty, which gives an empty result.
std::vector<std::size_t> minimum_spanning_tree(const DistanceMatrix& d, std::size_t root);

// Depth-first pre-order of the MST rooted at `start`, children visited nearest first. The
// result lists every node once and begins with `start`: read it as an open path from `start`,
// or as a closed tour by returning to `start`. ParameterError if start is out of range (an
// empty matrix gives an empty order).
std::vector<std::size_t> mst_preorder(const DistanceMatrix& d, std::size_t start);

}  // namespace sightline
