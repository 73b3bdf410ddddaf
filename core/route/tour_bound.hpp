#pragma once
// Held-Karp lower bound on the optimal tour length: the 1-tree relaxation with node penalties pi
// improved by subgradient optimisation (Held & Karp 1971; step sizes after Held, Wolfe & Crowder
// 1974). For any pi, the cheapest 1-tree under costs d(u,v) + pi_u + pi_v, minus 2*sum(pi), is
// no longer than any tour, because a tour is a 1-tree in which every degree is 2 (so the
// penalties add exactly 2*sum(pi)). The bound is therefore valid at every iterate; we return the
// best one seen. Each iteration is one dense Prim, O(n^2); about 300 iterations (~1 ms each
// at n = 1000) reach the plateau, where the step factor falls below 1e-3 and the loop stops.
//
// Closed tour: the 1-tree is a spanning tree on all nodes but a special node r (node 0) plus the
// two cheapest edges at r.
//
// Open path from a fixed start s with a free end: add a dummy node z with d(z,v) = 0 for every v
// and pi_z = 0. Every such path P ending at e becomes the tour P + (e,z) + (z,s) of the same
// length, and that tour is a 1-tree with special node z that contains the edge (z,s). So the
// cheapest 1-tree *containing (z,s)* is a valid relaxation: a spanning tree on the real nodes,
// plus the edge (z,s) (cost pi_s), plus the cheapest other edge at z (cost min over v != s of
// pi_v). Bound = MST_pi + pi_s + min_{v != s} pi_v - 2*sum(pi). With pi = 0 this is the MST,
// which no path (itself a spanning tree) can undercut.
#include <cstddef>
#include <limits>

#include "core/route/distance_matrix.hpp"
#include "core/stop_condition.hpp"

namespace sightline {

struct BoundOptions {
  bool closed = false;
  std::size_t start = 0;  // open path only
  // Best known tour or path length; sets the step size (smaller is better, must be >= the
  // optimum for the usual step rule; a poor value only slows convergence, never breaks validity).
  double upper_bound = std::numeric_limits<double>::infinity();
  std::size_t max_iterations = 1000;
  StopCondition stop;  // the subgradient steps end when it expires (deadline only)
};

// Lower bound on the shortest closed tour or open path from options.start visiting every node.
// n <= 1 gives 0; a closed tour of 2 or 3 nodes and an open path of 2 nodes are solved exactly.
// ParameterError if start is out of range (open path, n > 0).
double held_karp_bound(const DistanceMatrix& d, const BoundOptions& options);

}  // namespace sightline
