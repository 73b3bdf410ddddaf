#pragma once
// Local search for a short tour on a symmetric distance matrix: 2-opt and Or-opt (moving a
// segment of 1-3 nodes elsewhere, in either orientation), restricted to the K nearest
// neighbours of each node and driven by a queue of "dirty" nodes (don't-look bits), repeated
// until no improving move is left. Then an iterated local search: a seeded, local double-bridge
// kick followed by local search, keeping the result only when it is shorter.
//
// Representation: the tour is an array plus the position of every node; a segment reversal
// reverses the shorter side of the cycle. The open path from a fixed start is searched as a
// closed tour with one extra "dummy" node at distance 0 from everyone whose edge to the start is
// frozen: every closed tour through that edge, cut at the dummy, is a path from the start with a
// free end, and both have the same length.
//
// Cost: O(n^2 log K) for the neighbour lists, O(n) per applied move in the worst case (one to
// three reversals), O(n) per rejected kick (restoring the best tour). Default kicks = 20 n
// (at least 200): about 0.15 s of CPU for n = 1000.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/route/distance_matrix.hpp"
#include "core/stop_condition.hpp"

namespace sightline {

struct ImprovementOptions {
  static constexpr std::size_t kAuto = static_cast<std::size_t>(-1);
  std::size_t neighbours = 10;  // candidate list length K (clamped to n - 1)
  // Perturbation rounds after the first local optimum; kAuto picks a count that grows with n.
  std::size_t kicks = kAuto;
  std::uint64_t seed = 0;
  // Ends the perturbation rounds when it expires (the first descent always completes; deadline
  // only). Results are deterministic for a seed unless this is what stops the rounds.
  StopCondition stop;
};

// Returns a tour no longer than `order` (ParameterError unless `order` lists every node of `d`
// exactly once). closed: a cycle, returned rotated to begin at order[0]. Open: a path whose first
// node order[0] stays first; the last node is free.
std::vector<std::size_t> improve_tour(const DistanceMatrix& d, std::vector<std::size_t> order,
                                      bool closed, const ImprovementOptions& options = {});

}  // namespace sightline
