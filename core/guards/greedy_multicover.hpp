#pragma once
// Greedy set multicover for photogrammetry coverage (core/guards/view_demand.hpp): from a pool
// of viewpoints with their visible sets, repeatedly take the one that meets the most demand
// (area x units it adds / units) until `target_area` meets the rule. The baseline the
// multi-view loop is measured against, and its re-solve over the loop's own candidates.
//
// Evaluation is lazy: gains are kept in a max-heap and recomputed when they reach the top; a
// recomputed gain still at least the next stale one is taken. Single-view gains only fall as
// views are taken (submodular), so there lazy greedy is exact greedy; a pair gain can rise
// (a view pairs with one taken later), so here a stale gain may be too low and lazy greedy is
// a heuristic close to greedy. Deterministic (ties to the lower index).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/geometry/patches.hpp"
#include "core/guards/view_demand.hpp"

namespace sightline {

// Indices into the pool, in the order taken, and each one's gain when taken (m^2). `seen[c]`
// is ascending; stops early when no viewpoint adds demand.
struct MulticoverChoice {
  std::vector<std::size_t> chosen;
  std::vector<double> gain;
  double met_area = 0.0;
};
// The re-solve after the multi-view loop (core/guards/guard_selection.cpp): greedy multicover
// over every candidate the loop drew, then the multi-view pruning; its guards replace the
// loop's when fewer.
struct MulticoverStats {
  std::size_t pool = 0;           // candidates (0: not run)
  std::size_t loop_guards = 0;    // the loop's, after its pruning and slack drop
  std::size_t greedy_guards = 0;  // greedy multicover's over the pool, after the same
  bool used = false;              // greedy's replaced the loop's
  std::size_t rays = 0;
  double ms = 0.0;
};

MulticoverChoice greedy_multicover(const PatchSet& patches, const MultiViewRule& rule,
                                   std::span<const Vec3> positions,
                                   std::span<const std::vector<std::uint32_t>> seen,
                                   double target_area);

}  // namespace sightline
