#pragma once
// A lower bound on the number of guards a plan needs, reported next to its guard count:
// the larger of
//   - the witness bound (core/guards/witness_bound.hpp): any viewpoints inside the workspace
//     that see every patch the plan covers number at least this many;
//   - the LP relaxation of set cover (core/guards/cover_lp.hpp) over a candidate pool (the
//     plan's guards plus candidates drawn as the guard loop draws them): any cover of the same
//     patches drawn from THAT POOL needs at least this many. It is relative to the pool and is
//     never a bound on all placements.
#include <cstdint>
#include <string>

#include "core/free_space/free_space.hpp"
#include "core/geometry/visibility.hpp"
#include "core/guards/guard_selection.hpp"

namespace sightline {

struct GuardBoundOptions {
  // Extra candidates: draws_per_patch for each of pool_patches evenly spread covered patches.
  // Their visible sets are the cost (each sees every patch in range), so the pool stays small.
  std::size_t pool_patches = 100;
  std::size_t draws_per_patch = 2;
  std::size_t max_lp_rows = 3'000;  // the most constraining rows kept (fewer rows: still a bound)
  // Occlusion rays the extra candidates may cast (their visible sets are the bound's main
  // cost): candidates are taken in draw order while their culled sets fit. The plan's guards
  // reuse their own visible sets and cost nothing. SIZE_MAX = no budget.
  std::size_t ray_budget = SIZE_MAX;
  std::uint64_t seed = 1;
};

struct GuardBound {
  std::size_t lower = 0;        // max(witness, lp_pool)
  std::string method;           // "witness", "lp_pool" or "none" (no covered surface)
  std::size_t witness = 0;      // valid for any placement inside the workspace
  std::size_t lp_pool = 0;      // valid for covers drawn from the pool only
  double lp_value = 0.0;        // the LP optimum before rounding up
  bool lp_solved = false;
  std::size_t pool = 0;         // candidates in the pool (the plan's guards included)
  std::size_t rays = 0;         // occlusion rays cast for the extra candidates
  double ms = 0.0;
};

// Bounds for covering exactly the patches `result` covers (result.covered). result.guards'
// `seen` must be their visible sets (as finish_guards leaves them).
GuardBound compute_guard_bound(const Mesh& mesh, const VisibilityKernel& kernel, const FreeSpace& space,
                               const GuardResult& result, const GuardBoundOptions& options = {});

}  // namespace sightline
