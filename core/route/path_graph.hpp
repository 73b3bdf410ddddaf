#pragma once
// The collision-free graph a stored path gives: its vertices (points closer than `merge` are
// one node, so a path that comes back through a point becomes a junction) joined by its
// segments. Every edge is a segment of the planned path, so any walk on this graph is as
// collision-free as the path itself; shortest walks between marked nodes let missions reach
// guards in another order than the tour's without a new collision check. Units: metres.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/math.hpp"

namespace sightline {

class PathGraph {
 public:
  // `path`: the polyline (>= 1 point). merge: points closer than this are one node (>= 0).
  explicit PathGraph(std::span<const Vec3> path, double merge = 1e-6);

  std::size_t node_count() const { return nodes_.size(); }
  const Vec3& node(std::size_t i) const { return nodes_[i]; }
  // The node path point `i` was merged into.
  std::size_t node_of_point(std::size_t i) const { return point_node_[i]; }

  // Adds a straight edge between nodes a and b (the caller has proven it collision-free, e.g.
  // with FreeSpace::segment_free). Call before solve_from.
  void add_edge(std::size_t a, std::size_t b);

  // Shortest walks from `sources` (node ids) to every node: call once, then ask for distances
  // and walks between any source and any node.
  void solve_from(std::span<const std::size_t> sources);
  // Length of the shortest walk from source number `s` (index into the sources given) to node
  // `to`; +inf when none.
  double distance(std::size_t s, std::size_t to) const { return dist_[s * nodes_.size() + to]; }
  // Edges on that walk (its nodes less one); 0 from a node to itself.
  std::size_t hops(std::size_t s, std::size_t to) const { return hops_[s * nodes_.size() + to]; }
  // The walk's nodes from the source to `to`, both included.
  std::vector<std::size_t> walk(std::size_t s, std::size_t to) const;

 private:
  std::vector<Vec3> nodes_;
  std::vector<std::size_t> point_node_;
  std::vector<std::vector<std::pair<std::size_t, double>>> adjacent_;
  std::vector<std::size_t> sources_;
  std::vector<double> dist_;           // sources x nodes
  std::vector<std::uint32_t> parent_;  // sources x nodes, the previous node on the walk
  std::vector<std::uint32_t> hops_;    // sources x nodes
};

}  // namespace sightline
