#pragma once
// Fewer guards by local search after the loop: two guards are replaced by one new viewpoint
// that sees everything only they saw. The randomized loop places each guard for one round's
// hard patch, so late guards often mop up a little area each that a single well-placed
// viewpoint sees at once; greedy over a large pool finds those viewpoints, at 10-100x the cost.
// Here the search is local and cheap: a new viewpoint is drawn where it sees one of the pair's
// uniquely covered patches (as the loop draws), and it is tested only against the patches
// that would be lost (rays stop at the first loss beyond the slack); a pair that found no merge
// is tried again only once what it would lose, or the slack, has changed. Guards whose unique area
// fits in the slack above the coverage target are simply dropped. When no pair merges any
// more, each guard is relocated to a viewpoint that still sees what only it saw and sees more
// of the other guards' unique patches (overlaps grow, so drops and merges open up again).
// Last, the cover is solved again (greedy, then redundancy pruning) over every viewpoint whose
// full visible set the step computed, at no ray cost. Merges and moves repeat in rounds (fresh
// draws, the pair memo cleared) while the ray budget lasts and a round changes something, at
// most max_passes + 1 rounds. (3-for-2 swaps were removed: relocations did their work.)
#include <cstddef>
#include <cstdint>

#include "core/free_space/free_space.hpp"
#include "core/geometry/visibility.hpp"
#include "core/stop_condition.hpp"

namespace sightline {

struct GuardResult;  // core/guards/guard_selection.hpp

struct MergeOptions {
  double coverage_target = 0.99;    // of the reachable area, as the loop's
  std::size_t draws_per_pair = 64;  // new viewpoints tried for one pair of guards
  std::size_t neighbours = 6;       // nearest other guards paired with each guard
  std::size_t max_passes = 4;       // sweeps over the guards while one finds a merge
  bool moves = true;                // relocation after the pair merges
  std::size_t draws_per_move = 64;  // new viewpoints tried for one guard's relocation
  bool resolve = true;              // greedy re-solve over every visible set held, at the end
  std::size_t ray_budget = 0;       // occlusion rays and draws; 0 = unlimited
  StopCondition stop;               // the plan's time limit: the step stops improving then
  std::uint64_t seed = 1;
};

struct MergeStats {
  std::size_t before = 0;       // guards in (after the loop's pruning)
  std::size_t after = 0;        // guards out
  std::size_t merges = 0;       // pairs replaced by one viewpoint
  std::size_t dropped = 0;      // guards dropped into the slack above the target
  std::size_t pairs = 0;        // pairs tried
  std::size_t moves = 0;        // guards relocated
  std::size_t moves_tried = 0;  // relocations tried
  std::size_t resolved = 0;     // guards fewer from the final re-solve (0: not taken)
  std::size_t rays = 0;         // occlusion rays cast (draws and tests)
  bool budget_hit = false;      // stopped by ray_budget
  double ms = 0.0;
};

// `result` must be finished (finish_guards: full visible sets and coverage); omnidirectional
// guards only. Coverage never falls below min(target * reachable area, coverage before) (the
// reachable area counting the patches given up as unreachable that new viewpoints see), and
// no covered patch becomes unreachable. New viewpoints are free in `space` (the loop's draws).
// Deterministic for a seed whatever the thread count.
MergeStats merge_guards(const VisibilityKernel& kernel, const FreeSpace& space,
                        const MergeOptions& options, GuardResult& result);

}  // namespace sightline
