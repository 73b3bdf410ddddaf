#pragma once
// Shortest roadmap paths between the terminals (the start and every reachable guard), as a
// symmetric n x n distance matrix for the tour solver, with the roadmap polyline behind every
// entry.
//
// Terminal 0 is the start; terminals 1..n-1 are the reachable guards in ascending guard order.
// Distances are metres along roadmap edges.
//
// Legs. One Dijkstra run per terminal (in parallel; deterministic) stops once it has settled
// its `nearest` nearest other terminals; each pair a run settled is a leg with its exact
// shortest roadmap distance and path (from the run of the lower terminal when both runs found
// the pair). A run settles only the roadmap around its terminal, so the cost grows with
// terminals x nearest instead of terminals x roadmap (one full search per guard over a roadmap
// that itself grows with the guards was quadratic). Pairs that are no leg travel along legs:
// their entry is the shortest chain of legs (Dijkstra over the leg graph), which is a real
// roadmap path, so never shorter than the exact distance and often equal (the tour mostly
// joins near neighbours, which are legs). The nearest-terminal legs alone may leave groups of
// terminals unjoined; so every pair of terminals whose roadmap Voronoi regions touch (one
// multi-source search from all terminals) is a leg too, its path through the shared roadmap
// edge. The Voronoi legs join every terminal of a connected roadmap component, so the matrix
// is finite whenever every terminal shares the start's component (always true here).
// With at most all_pairs_up_to (or nearest + 1) terminals every pair is a leg: the matrix is
// exact, as small plans had it before legs.
//
// The matrix is exactly symmetric: entry (i, j) and (j, i) come from the same computation and
// a path's length is its entry (up to rounding). Being shortest-path lengths in the leg graph,
// the entries obey the triangle inequality (up to rounding).
//
// `lower` is a second matrix, entrywise at most the exact roadmap distance: the entry itself
// for a nearest-terminal leg, else the larger of the straight distance and both runs' search
// radii (a terminal a run did not settle is at least that far from it). A Held-Karp bound on
// it bounds every tour over the roadmap, whatever the legs.
//
// Memory: n * n distances (twice) and leg indices; the legs' node paths.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/route/roadmap.hpp"

namespace sightline {

struct ShortestPathOptions {
  // Other terminals each terminal gets an exact leg to (its nearest by roadmap distance); >= 1.
  // Above the tour's candidate lists (10 nearest), so those are exact.
  std::size_t nearest = 16;
  // Up to this many terminals every pair is a leg (exact; cheap at that size).
  std::size_t all_pairs_up_to = 64;
};

struct ShortestPaths {
  std::size_t n = 0;                         // terminals
  std::vector<std::uint32_t> terminal_node;  // roadmap node of each terminal
  std::vector<std::int64_t> terminal_guard;  // guard index of each terminal, -1 for the start
  std::vector<double> distance;              // n * n, row-major, metres; diagonal 0
  std::vector<double> lower;                 // n * n, <= the exact roadmap distance (see above)
  bool exact = true;             // every pair is a leg: distance is the exact roadmap distance
  std::size_t nearest_legs = 0;  // legs from the nearest-terminal runs
  std::size_t voronoi_legs = 0;  // further legs between touching Voronoi regions
  double compute_ms = 0.0;

  double at(std::size_t i, std::size_t j) const { return distance[i * n + j]; }
  // Roadmap node ids from terminal i to terminal j, both included (one node when i == j).
  std::vector<std::uint32_t> node_path(std::size_t i, std::size_t j) const;
  // The same path as points.
  std::vector<Vec3> polyline(const Roadmap& roadmap, std::size_t i, std::size_t j) const;

  // A leg: roadmap nodes leg_nodes[leg_offset[k] .. leg_offset[k + 1]) from terminal
  // leg_from[k] to terminal leg_to[k] (leg_from < leg_to).
  std::vector<std::uint32_t> leg_from, leg_to;
  std::vector<std::size_t> leg_offset{0};
  std::vector<std::uint32_t> leg_nodes;
  // via[i * n + j]: the last leg on i's shortest path to j (kNoLeg for j == i); the path
  // between i and j is read from row min(i, j), the row its entry came from.
  std::vector<std::uint32_t> via;
  static constexpr std::uint32_t kNoLeg = UINT32_MAX;
};

// Unreachable guards are not terminals. With the start not free there is one terminal, the
// start. Throws ParameterError("nearest") for options.nearest == 0.
ShortestPaths compute_shortest_paths(const Roadmap& roadmap,
                                     const ShortestPathOptions& options = {});

}  // namespace sightline
