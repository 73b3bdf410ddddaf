#pragma once
// Free-space probabilistic roadmap (Kavraki et al.'s PRM) that connects the start and the guards.
//
//   nodes = start + guards + random free samples
//   connect every node to its k nearest nodes; keep an edge when FreeSpace::segment_free accepts
//   it (so clearance holds along the whole edge); track components with union-find
//   while some guard is outside the start's component, the node budget allows and the last
//   max_stalled_rounds rounds connected some guard:
//     add a batch of samples and connect the new nodes the same way
// With reachable free space (FreeSpace::reachable()), guards still outside the start's
// component when sampling stops are joined through the voxel graph: a breadth-first search
// over reachable voxels from the voxels of the start's component, whose path (voxel centres,
// shortened where FreeSpace::segment_free allows) becomes nodes and edges. Face-adjacent
// reachable voxels form a box that is clear as a whole, so those edges are free by
// construction and every guard in reachable space gets connected. Guards still outside
// (no reachable space, or not in it) are reported as unreachable in the result; that is an
// expected outcome, not an error.
//
// Sampling. Half of each batch (options.near_fraction) is drawn near guards that are not yet
// connected, the rest uniformly in the workspace. Guards sit near the surface, which is where
// the obstacles and narrow passages are; uniform samples alone waste most of the budget in
// empty space in big workspaces. A near sample is guard + r * (random unit vector), with r
// log-uniform in [r_min, r_max(round)]: r_min = max(2 * clearance, diagonal / 1000) and r_max
// starts at diagonal / 16 and doubles each round up to the diagonal. Log-uniform radii give
// every scale the same share, so both the tight space around a guard and the way out of a
// pocket get samples; the growing r_max widens the search when nearby samples did not help.
//
// Determinism. Sample i of round r comes from Rng::for_item(seed, r, i); candidate edges are
// listed in a fixed order, checked in parallel into a flag array and added in that order, so
// the roadmap is identical for a seed whatever the thread count.
//
// Units: metres (positions and edge lengths), milliseconds for build_ms.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/free_space/free_space.hpp"
#include "core/stop_condition.hpp"

namespace sightline {

struct RoadmapOptions {
  std::uint64_t seed = 1;
  std::size_t neighbours = 14;       // k nearest nodes each node is connected to; >= 1
  std::size_t initial_samples = 0;   // random nodes before the first connection; 0 = automatic
                                     // (max(100, number of guards))
  std::size_t batch = 0;             // random nodes per growth round; 0 = automatic
                                     // (max(100, 8 x guards not yet connected))
  std::size_t max_nodes = 30'000;    // total node budget, start and guards included
  double near_fraction = 0.5;        // share of samples drawn near unconnected guards, [0, 1]
  std::size_t draws_per_sample = 16;  // attempts to find a free point for one sample; >= 1
  // Stop growing after this many consecutive rounds that connect no further guard (0 = never):
  // a guard in a pocket with no way out (or only a passage below the sampling resolution)
  // would otherwise spend the whole node budget, and every extra node slows the shortest paths.
  std::size_t max_stalled_rounds = 12;
  StopCondition stop;          // no further growth round starts once it expires (deadline only)
  bool voxel_links = true;     // join leftover guards through reachable voxels (see above)

  // Throws ParameterError("roadmap.<field>") for a value out of range.
  void validate() const;
};

struct RoadmapEdge {
  std::uint32_t a = 0;  // node ids, a < b
  std::uint32_t b = 0;
  double length = 0.0;  // metres
};

struct RoadmapStats {
  std::size_t nodes = 0;
  std::size_t edges = 0;
  std::size_t rounds = 0;        // growth rounds after the initial build
  std::size_t edge_checks = 0;   // FreeSpace::segment_free calls (each casts rays and queries
                                 // the distance field)
  std::size_t point_checks = 0;  // FreeSpace::is_free calls while sampling
  std::size_t voxel_links = 0;   // guards joined through the voxel graph
  double build_ms = 0.0;
};

struct Roadmap {
  // Node 0 is the start, nodes 1..guards are the guards in input order, then the samples.
  std::vector<Vec3> nodes;
  std::size_t guard_count = 0;
  // Every accepted edge once, sorted by (a, b).
  std::vector<RoadmapEdge> edges;
  // CSR adjacency: the neighbours of node v are adjacency[offsets[v] .. offsets[v + 1]), with
  // the edge lengths in weights at the same positions; each edge appears in both directions.
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint32_t> adjacency;
  std::vector<double> weights;
  // Per node: the id of its connected component's representative (smallest node id in it).
  std::vector<std::uint32_t> component;
  bool start_free = false;  // the start itself is a free point (otherwise nothing is reachable)
  // Per guard (input order): 1 when connected to the start.
  std::vector<std::uint8_t> guard_reachable;
  std::vector<std::uint32_t> unreachable_guards;  // guard indices, ascending
  RoadmapStats stats;

  static constexpr std::uint32_t start_node() { return 0; }
  static std::uint32_t guard_node(std::size_t guard) {
    return static_cast<std::uint32_t>(guard + 1);
  }
  std::size_t node_count() const { return nodes.size(); }
};

// Builds the roadmap. Guards that are not free points (FreeSpace::is_free false) are kept as
// nodes without edges and reported unreachable. Throws ParameterError for invalid options.
Roadmap build_roadmap(const FreeSpace& space, std::span<const Vec3> guards, const Vec3& start,
                      const RoadmapOptions& options = {});

// p joins the start's component by one straight free move (FreeSpace::segment_free) to one of
// its `tries` nearest nodes there: a point a path is sure to reach. Thread-safe.
bool joins_start(const FreeSpace& space, const Roadmap& map, const Vec3& p, std::size_t tries = 8);

}  // namespace sightline
