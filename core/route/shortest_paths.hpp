#pragma once
// Shortest roadmap paths between the terminals (the start and every reachable guard): one
// Dijkstra run per terminal, in parallel, giving a symmetric n x n distance matrix for the tour
// solver and the predecessor tree of every run, so the roadmap polyline between any two
// terminals can be rebuilt.
//
// Terminal 0 is the start; terminals 1..n-1 are the reachable guards in ascending guard order.
// Distances are metres along roadmap edges. The matrix is exactly symmetric: entry (i, j) and
// (j, i) both come from the run of terminal min(i, j), and paths are rebuilt from that same run,
// so a path's length is the matrix entry. Being shortest-path lengths, the entries obey the
// triangle inequality (up to floating-point rounding).
//
// Memory: n * nodes predecessor entries (4 bytes each).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/route/roadmap.hpp"

namespace sightline {

struct ShortestPaths {
  std::size_t n = 0;                         // terminals
  std::vector<std::uint32_t> terminal_node;  // roadmap node of each terminal
  std::vector<std::int64_t> terminal_guard;  // guard index of each terminal, -1 for the start
  std::vector<double> distance;              // n * n, row-major, metres; diagonal 0
  // predecessor[i][v]: the node before v on the shortest path from terminal i, kNoNode for the
  // terminal itself and for nodes the run did not settle (a run stops once every terminal it
  // is responsible for, j > i, is settled).
  std::vector<std::vector<std::uint32_t>> predecessor;
  double compute_ms = 0.0;

  static constexpr std::uint32_t kNoNode = UINT32_MAX;

  double at(std::size_t i, std::size_t j) const { return distance[i * n + j]; }
  // Roadmap node ids from terminal i to terminal j, both included (one node when i == j).
  std::vector<std::uint32_t> node_path(std::size_t i, std::size_t j) const;
  // The same path as points.
  std::vector<Vec3> polyline(const Roadmap& roadmap, std::size_t i, std::size_t j) const;
};

// Runs Dijkstra from every terminal (in parallel; deterministic). Unreachable guards are not
// terminals. With the start not free there is one terminal, the start.
ShortestPaths compute_shortest_paths(const Roadmap& roadmap);

}  // namespace sightline
