#pragma once
// Fewer guards for photogrammetry coverage (core/guards/view_demand.hpp) by local search after
// the multi-view loop and its greedy re-solve: the multi-view counterpart of guard_merge.
// - Pair merge: two guards g, h are replaced by one viewpoint when the area meeting the rule
//   (K views and a pair within the triangulation angles) stays at least the floor. The
//   viewpoint comes from the pool the loop drew (whose visible sets the re-solve computed, so
//   it costs no rays): those that see the pair's most constrained lost patch (the one that
//   fewest pool viewpoints see); failing those, from fresh viewpoints drawn around the pair's
//   lost patches (by area, as the loop draws; with a camera aimed at them), each tested only on
//   the patches whose rule can change (the lost ones and those not meeting it).
// - Relocation: a guard moves to the pool viewpoint that most raises the area meeting the rule
//   (its own patches kept but for the slack); the slack grows, so a later drop opens up.
// - Drops: a guard goes when the area meeting the rule stays at least the floor without it.
// The pool's steps (no rays) repeat while one changes something, at most max_passes rounds;
// then fresh draws for the pairs the pool could not merge, each sweep that merges followed by
// the pool's rounds again, while the ray budget lasts; last, the drops once more (the pruning
// after the search). The pool scores of one pair or relocation are capped at pool_per_pair
// viewpoints (an even spread over those that see the narrowest lost patch). Every change is applied
// and checked exactly (and undone should the floor fail), so the guard count never rises and the
// area meeting the rule never falls below the floor. Deterministic for a seed whatever the thread
// count: decisions are sequential, candidates are scored in parallel, and each fresh draw has its
// own stream keyed by (seed, batch, draw).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/camera/camera_model.hpp"
#include "core/camera/frame.hpp"
#include "core/free_space/free_space.hpp"
#include "core/geometry/visibility.hpp"
#include "core/guards/view_demand.hpp"
#include "core/stop_condition.hpp"

namespace sightline {

struct Guard;  // core/guards/guard_selection.hpp

struct ViewMergeOptions {
  std::size_t neighbours = 6;       // nearest other guards paired with each guard
  std::size_t pool_per_pair = 128;  // pool viewpoints scored for one pair or one relocation
  std::size_t draws_per_pair = 8;   // fresh viewpoints drawn for a pair the pool cannot merge
  std::size_t max_passes = 4;       // rounds of drops, merges and relocations while one changes
  bool moves = true;                // relocations
  std::size_t ray_budget = 0;       // occlusion rays of the fresh draws; 0 = unlimited
  StopCondition stop;               // the plan's time limit: the step stops improving then
  std::uint64_t seed = 1;
};

struct ViewMergeStats {
  std::size_t before = 0;      // guards in (0: not run)
  std::size_t after = 0;       // guards out
  std::size_t merges = 0;      // pairs replaced by one viewpoint
  std::size_t from_draws = 0;  // of which by a freshly drawn viewpoint
  std::size_t moves = 0;       // guards relocated
  std::size_t dropped = 0;     // guards dropped into the slack above the floor
  std::size_t pairs = 0;       // pairs tried
  std::size_t draws = 0;       // fresh viewpoints drawn
  std::size_t rays = 0;        // occlusion rays cast (fresh draws and their full visible sets)
  bool budget_hit = false;     // stopped by ray_budget
  double ms = 0.0;
};

// A viewpoint of the pool: its pose (the orientation unused without a camera) and its full
// visible set (ascending), as finish_guards computes it.
struct PoolView {
  Pose pose;
  std::vector<std::uint32_t> seen;
};

// `guards` must have full visible sets. The area meeting `rule` stays at least
// min(floor_area, its area before) plus `target_share` of each patch marked `unreachable` that
// no guard saw before and one sees after (the reachable base grows by it). Guards out keep
// their order (merged and moved viewpoints after the rest), with full visible sets and, as
// new_area, the area each one's removal would take below the rule (the prune's order).
// New viewpoints are free in `space` (the loop's draws); `camera` as the loop's (nullptr:
// omnidirectional).
ViewMergeStats merge_view_guards(const VisibilityKernel& kernel, const FreeSpace& space,
                                 const CameraModel* camera, const MultiViewRule& rule,
                                 double floor_area, std::span<const std::uint8_t> unreachable,
                                 double target_share, std::vector<PoolView> pool,
                                 const ViewMergeOptions& options, std::vector<Guard>& guards);

}  // namespace sightline
