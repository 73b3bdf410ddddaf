#pragma once
// A planar workspace together with its occlusion grid: what every planar algorithm reads.
// Plain values (no internal references), so a scene can be moved and copied freely.
#include "core/planar/polygon.hpp"
#include "core/planar/segment_grid.hpp"

namespace sightline {

class PlanarScene {
 public:
  explicit PlanarScene(PlanarWorkspace ws) : ws_(std::move(ws)), grid_(ws_) {}

  const PlanarWorkspace& workspace() const { return ws_; }
  const PlanarSegmentGrid& grid() const { return grid_; }

  // Is p in the free region and at least `clearance` metres from every wall?
  bool is_free(const Vec2& p, double clearance = 0.0) const {
    if (!ws_.contains(p)) return false;
    return !(clearance > 0.0) || grid_.distance_to_walls(ws_, p, clearance) >= clearance;
  }
  // Exact: does the closed segment stay in the closed free region (see core/planar/segment_grid.hpp)?
  bool segment_free(const Vec2& p, const Vec2& q,
                    std::uint32_t skip = PlanarSegmentGrid::kNoEdge) const {
    return grid_.segment_free(ws_, p, q, skip);
  }

 private:
  PlanarWorkspace ws_;
  PlanarSegmentGrid grid_;
};

}  // namespace sightline
