#pragma once
// Photogrammetry coverage as a demand of the covering loop (core/guards/covering_loop.hpp): a
// patch needs K views and, for K >= 2, a pair within the triangulation angles (K + 1 units,
// core/guards/view_demand.hpp). A candidate scores the demand it would meet, area-weighted
// (SurfaceWorkspace::choose_for_demand), and must add to the round's target; its view counts
// on every patch it sees whose demand is not met (a view that meets nothing now may pair with
// a later one). The draws and their streams are the single-view loop's.
#include <cstdint>
#include <span>
#include <vector>

#include "core/camera/frame.hpp"
#include "core/guards/covering_loop.hpp"
#include "core/guards/view_demand.hpp"

namespace sightline {

// A view already taken (kept guards when surface is handed back): position and the ids it sees.
struct PriorView {
  Vec3 position;
  std::span<const std::uint32_t> seen;
};

class MultiViewDemand {
 public:
  // `centres` (per patch) and `prior` must outlive this object. Throws ParameterError naming
  // views_per_point or triangulation_angle.
  MultiViewDemand(const MultiViewRule& rule, std::span<const Vec3> centres,
                  std::span<const PriorView> prior = {})
      : demand_(checked(rule), centres), prior_(prior) {}

  std::size_t units() const { return demand_.rule().units(); }
  template <class Workspace>
  std::size_t choose(const Workspace& ws, std::span<Pose> cands, std::uint32_t target,
                     const PatchMask& settled, std::vector<std::uint32_t>& seen, double& score,
                     LoopCounters& counters) const {
    return ws.choose_for_demand(cands, target, settled, demand_, seen, score, counters);
  }
  bool add(std::uint32_t id, const Vec3& position) {
    demand_.add(id, position);
    return demand_.met(id);
  }
  bool add(std::uint32_t id, const Pose& view) { return add(id, view.position); }
  template <class F>
  void for_each_prior(F f) const {
    for (const PriorView& v : prior_) f(v.position, v.seen);
  }

 private:
  static const MultiViewRule& checked(const MultiViewRule& rule) {
    rule.validate();
    return rule;
  }
  ViewDemand demand_;
  std::span<const PriorView> prior_;
};

}  // namespace sightline
