#pragma once
// The paper's comparison method: a fixed pool of candidate viewpoints (a regular grid over the
// part of the workspace that can see anything) and greedy set cover. Deterministic; no seed.
#include "core/guards/guard_selection.hpp"

namespace sightline {

struct GreedyOptions {
  double coverage_target = 0.99;   // of the area the pool can see, in (0, 1]
  std::size_t pool_size = 20'000;  // approximate number of grid points
  std::size_t max_guards = std::numeric_limits<std::size_t>::max();
  StopCondition stop;  // as CoveringOptions::stop (checked before each guard is taken)
  bool prune = true;
};

// Surface no pool point sees is reported unreachable (for this pool).
GuardResult select_guards_greedy(const VisibilityKernel& kernel, const FreeSpace& space,
                                 const GreedyOptions& options);

}  // namespace sightline
