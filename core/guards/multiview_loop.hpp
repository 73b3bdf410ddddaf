#pragma once
// The covering loop for photogrammetry coverage (core/guards/view_demand.hpp): the paper's
// loop shape (core/guards/covering_loop.hpp) with demand instead of a seen flag.
//
//   while met area < target * (reachable area - area given up):
//     p = a random patch still in demand
//     draw candidates from the region that sees p (the single-view draws), until k are valid
//     keep the candidate that adds to p's demand and meets the most demand (area-weighted)
//     record its view on every patch it sees that is still in demand
// Every round adds to p's progress (K + 1 units at most), so the loop terminates. A patch with
// no valid candidate is unreachable (as in the single-view loop); one whose candidates all fail
// to add to it (seen K times, no candidate pairs with one of its views) is given up, and both
// leave the target's base. Deterministic for a seed whatever the thread count (the draws'
// streams are the single-view loop's; choose_for_demand is deterministic).
#include <cstdint>
#include <span>
#include <vector>

#include "core/camera/frame.hpp"
#include "core/guards/covering_loop.hpp"
#include "core/guards/surface_workspace.hpp"
#include "core/guards/view_demand.hpp"

namespace sightline {

// A view already taken (kept guards when surface is handed back): position and the ids it sees.
struct PriorView {
  Vec3 position;
  std::span<const std::uint32_t> seen;
};

struct MultiViewOutcome {
  std::vector<Pose> guards;               // in the order they were chosen
  std::vector<double> new_demand;         // per guard: demand it met when chosen (m^2)
  std::vector<std::uint8_t> unreachable;  // per patch: no valid candidate (single view)
  std::vector<std::uint8_t> given_up;     // per patch: candidates but none added to it
  CoverageStatus status = CoverageStatus::Complete;
  std::size_t rounds = 0;
  std::size_t draws = 0;
  LoopCounters counters;
};

MultiViewOutcome run_multiview_loop(const SurfaceWorkspace& ws, const MultiViewRule& rule,
                                    const CoveringOptions& options,
                                    std::span<const PriorView> prior = {},
                                    const CoverProgressCallback& progress = {});

}  // namespace sightline
