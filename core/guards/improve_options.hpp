#pragma once
// The improvement steps after guard selection: redundancy pruning, the cover re-solve and the
// merges. The selectors run them on their own guards (select_guards, hand_back_surface; the
// greedy selector and the planar loop read `prune` only).
#include <cstddef>

#include "core/error.hpp"
#include "core/guards/cover_resolve.hpp"

namespace sightline {

struct ImproveOptions {
  // Drop guards whose patches (wall pieces in 2D) other guards all see. With K >= 2 views per
  // point: drop guards whose views the rule can spare (core/guards/view_prune.hpp).
  bool prune = true;
  // Re-solve the cover over the runners-up the loop scored (core/guards/cover_resolve.hpp);
  // omnidirectional only. The loop's guards stay when it finds no fewer.
  bool resolve = false;
  // Runners-up kept per round for the re-solve, >= 1.
  std::size_t resolve_per_round = ResolveOptions{}.per_round;
  // Viewpoints drawn after the loop (as its candidates are, around patches chosen by area)
  // added to the re-solve's pool; > 0 turns the re-solve on (not with a candidate filter,
  // GuardOptions::accept).
  std::size_t resolve_pool = 0;
  // After a loop that met its target: replace pairs of guards by one viewpoint and drop guards
  // into the slack above the target (core/guards/guard_merge.hpp); omnidirectional only, not
  // with a candidate filter. With K >= 2 views per point: drop guards into the slack above the
  // target (core/guards/view_prune.hpp), re-solve by greedy multicover over the loop's
  // candidates (core/guards/greedy_multicover.hpp), then the multi-view pair merge and
  // relocation (core/guards/view_merge.hpp).
  bool merge = true;

  // Throws ParameterError naming the setting (resolve_per_round).
  void validate() const {
    if (resolve_per_round == 0) throw ParameterError("resolve_per_round", "must be at least 1");
  }
};

}  // namespace sightline
