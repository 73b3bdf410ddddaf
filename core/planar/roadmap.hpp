#pragma once
// Connecting planar guards (the paper's Section 2.2): the workspace-guard roadmap and the
// shortest-paths graph.
//
// Roadmap nodes: the terminals (guards, plus a start if the caller adds one) followed by one
// corner node per reflex vertex of the free region. An edge joins two nodes wherever the
// straight segment stays inside the closed free region (exact test, core/planar/segment_grid.hpp),
// weighted by its length. With clearance 0 this contains the visibility graph, so shortest
// paths between terminals are exact Euclidean shortest paths (they bend only at reflex
// vertices).
//
// With a clearance c > 0 each reflex corner node is pushed off the walls along its free-angle
// bisector by c / sin(theta / 2) (theta = free angle > 180 deg), where the two walls' offset
// lines meet (capped at 4c for very sharp corners; beyond 90 deg from each wall any push >= c
// keeps distance c from both walls); corner nodes closer than c to any wall (e.g. in a corridor
// narrower than 2c) are dropped; edges must also keep distance >= c from every wall. Paths are
// then feasible for a disc of radius c, shortest among paths through those offset corners
// (they approximate the rounded offset boundary by its mitre, so they are slightly long).
//
// The paper's moving-window approximation is not needed: all pairs are tested (in parallel),
// so the graph is the complete visibility graph.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/planar/scene.hpp"

namespace sightline {

struct PlanarRoadmapOptions {
  double clearance = 0.0;  // metres, >= 0; ParameterError("clearance") otherwise
};

struct PlanarRoadmap {
  std::vector<Vec2> nodes;          // [0, terminal_count) terminals, then corner nodes
  std::size_t terminal_count = 0;
  std::vector<std::uint32_t> corner_vertex;  // workspace vertex of each corner node
  std::vector<std::vector<std::pair<std::uint32_t, double>>> adjacency;  // (node, metres)
  std::size_t edge_count = 0;       // undirected edges
};

// Builds the roadmap. Throws ParameterError("terminal") when a terminal is outside the free
// region or closer than the clearance to a wall (check a start with PlanarScene::is_free
// first to report it under its own flag).
PlanarRoadmap build_planar_roadmap(const PlanarScene& scene, std::span<const Vec2> terminals,
                                   const PlanarRoadmapOptions& options = {});

// Shortest paths between every pair of terminals.
struct PlanarDistances {
  std::size_t n = 0;            // terminal count
  std::vector<double> matrix;   // n x n, row-major, metres; +infinity when unreachable
  // pred[i][v]: the node before v on the shortest path from terminal i (UINT32_MAX: none).
  std::vector<std::vector<std::uint32_t>> pred;

  double at(std::size_t i, std::size_t j) const { return matrix[i * n + j]; }
  // Is every terminal reachable from every other?
  bool connected() const;
  // The polyline of the shortest path from terminal i to terminal j (both ends included;
  // empty when unreachable).
  std::vector<Vec2> path(const PlanarRoadmap& roadmap, std::size_t i, std::size_t j) const;
};

// Dijkstra from each terminal, in parallel (results independent of the thread count).
PlanarDistances planar_shortest_paths(const PlanarRoadmap& roadmap);

}  // namespace sightline
