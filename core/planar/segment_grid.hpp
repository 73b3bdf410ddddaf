#pragma once
// The planar occlusion kernel: wall segments bucketed in a uniform grid, queried by walking
// the cells a segment crosses (Amanatides-Woo) and testing each wall with exact predicates.
//
// Sight-line / free-segment semantics (segment_free): the closed free region is the free
// region plus its boundary. A segment is free when it stays inside that closed region:
//   * a proper crossing of any wall blocks it;
//   * a segment that passes exactly through a wall vertex is blocked only if it enters the
//     obstacle there (its direction leaves the vertex's closed free cone). So a sight line that
//     grazes a REFLEX vertex is NOT blocked, one that passes a convex vertex from outside is;
//   * running along a wall is allowed (the wall is part of the closed region).
// These rules are exact (every decision is a sign of an exact cross product), so a sight line
// and a roadmap edge through the same corner get the same answer. Grazing configurations have
// measure zero, so coverage does not depend on the choice; shortest paths need it (they bend
// exactly at reflex vertices).
//
// The cell size is sqrt(bounding-box area / wall count), at least the mean wall length / 2,
// so a cell holds O(1) walls on average; walls are bucketed by their bounding box grown by a
// tiny tolerance, so a wall touching a cell border is found from both sides.
#include <cstdint>
#include <limits>
#include <vector>

#include "core/planar/polygon.hpp"

namespace sightline {

class PlanarSegmentGrid {
 public:
  static constexpr std::uint32_t kNoEdge = std::numeric_limits<std::uint32_t>::max();
  static constexpr double kInfT = std::numeric_limits<double>::infinity();

  PlanarSegmentGrid() = default;
  explicit PlanarSegmentGrid(const PlanarWorkspace& ws);

  // Is the closed segment [p, q] inside the closed free region (rules above)? Wall `skip`
  // is ignored (the wall a sight line starts on). Endpoints may be wall vertices or lie on a
  // wall; then the segment must leave them into the free side.
  bool segment_free(const PlanarWorkspace& ws, const Vec2& p, const Vec2& q,
                    std::uint32_t skip = kNoEdge) const;
  // Distance t >= 0 along unit direction d from o to the first wall hit within t_max, or
  // +infinity. Floating point (used for sampling, not for decisions).
  double first_hit(const PlanarWorkspace& ws, const Vec2& o, const Vec2& d, double t_max) const;
  // Distance from p to the nearest wall if it is below `limit`, else `limit`.
  double distance_to_walls(const PlanarWorkspace& ws, const Vec2& p, double limit) const;
  // Is every wall at least `c` metres from the segment [p, q]? (c > 0.)
  bool keeps_clearance(const PlanarWorkspace& ws, const Vec2& p, const Vec2& q, double c) const;
  // Every pair of walls (i < j) whose bounding boxes share a cell, each pair once.
  template <class F>
  void for_each_candidate_pair(F&& f) const;

  double cell_size() const { return cell_; }

 private:
  // Calls f(cell index) for the cells the segment [p, q] crosses, in order from p; stops when
  // f returns true (and returns true).
  template <class F>
  bool walk(const Vec2& p, const Vec2& q, F&& f) const;
  int cx(double x) const;
  int cy(double y) const;
  std::size_t index(int ix, int iy) const { return static_cast<std::size_t>(iy) * nx_ + ix; }

  Vec2 origin_{0, 0};
  double cell_ = 1.0;
  double inv_cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_;  // CSR: cell c holds ids_[start_[c] .. start_[c+1])
  std::vector<std::uint32_t> ids_;
};

template <class F>
void PlanarSegmentGrid::for_each_candidate_pair(F&& f) const {
  for (std::size_t c = 0; c + 1 < start_.size(); ++c) {
    for (std::uint32_t i = start_[c]; i < start_[c + 1]; ++i)
      for (std::uint32_t j = i + 1; j < start_[c + 1]; ++j) {
        const std::uint32_t a = std::min(ids_[i], ids_[j]), b = std::max(ids_[i], ids_[j]);
        f(a, b, c);
      }
  }
}

}  // namespace sightline
