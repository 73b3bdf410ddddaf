#pragma once
// The tour step of the planner: order the guards so the robot's path between them is short.
// Works on a symmetric distance matrix only (shortest collision-free path lengths, typically).
// Pipeline: MST pre-order walk (2-approximation) -> 2-opt/Or-opt local search with seeded
// perturbation -> Held-Karp lower bound, so callers can report how far from optimal the tour
// can at most be. After the first descent, the perturbation rounds and the bound run as two
// parallel tasks (the bound's step sizes use the first descent's length), so results do not
// depend on the thread count.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/route/distance_matrix.hpp"
#include "core/stop_condition.hpp"

namespace sightline {

struct TourOptions {
  bool closed = false;     // closed tour (return to the first node) or open path
  std::size_t start = 0;   // first node of the result in both modes (fixed for the open path)
  std::uint64_t seed = 0;  // perturbation randomness; same seed => same order
  // Ends the improvement and the bound when it expires (the MST walk and the first local
  // descent always complete; deadline only). Results are deterministic unless it cuts a phase
  // short.
  StopCondition stop;
  // When set, the Held-Karp bound is computed on this matrix instead: one entrywise at most the
  // true travel costs, where `d` holds upper bounds for some pairs (ShortestPaths::lower), so
  // the bound holds for every tour in the true metric. Same size as `d`.
  const DistanceMatrix* bound_distances = nullptr;
};

struct TourResult {
  std::vector<std::size_t> order;  // every node once; order[0] == options.start
  double mst_preorder_length = 0.0;
  double improved_length = 0.0;  // length of `order` (closed: including the return edge)
  double lower_bound = 0.0;      // <= the optimal length; <= improved_length
};

// ParameterError if start is out of range (n > 0). Invalid
// distances cannot reach here: DistanceMatrix rejects NaN/negative/infinite entries on entry.
// n = 0 gives an empty order; n <= 3 is solved exactly.
TourResult solve_tour(const DistanceMatrix& d, const TourOptions& options = {});

}  // namespace sightline
