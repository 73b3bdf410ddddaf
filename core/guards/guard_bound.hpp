#pragma once
// Lower bounds on the number of guards a plan needs, reported next to its guard count.
// Two of them hold for ANY placement of viewpoints inside the workspace box (under the plan's
// range and incidence; a camera or free space only restrict placements further, so they hold
// there too), and `lower` is the larger of them; the plan's gap is guards / lower:
//   - the witness bound (core/guards/witness_bound.hpp): patches no two of which one
//     viewpoint can see, each needing its own guard;
//   - the fractional witness bound (core/guards/fractional_witness.hpp): weights on patches
//     that no point of the workspace sees more than 1 of, certified by branch and bound.
// A third, pool_lp, is of another kind and never enters `lower` or the gap: the LP relaxation
// of set cover (core/guards/cover_lp.hpp) over a candidate pool (the plan's guards plus
// candidates drawn as the guard loop draws them) bounds only covers drawn from THAT POOL.
#include <cstdint>
#include <string>

#include "core/free_space/free_space.hpp"
#include "core/geometry/visibility.hpp"
#include "core/guards/fractional_witness.hpp"
#include "core/guards/guard_selection.hpp"
#include "core/stop_condition.hpp"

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
  // The fractional witness bound's limits; its time_s is set to what is left of time_s.
  FractionalWitnessOptions fractional;
  double time_s = kInf;  // seconds for the whole bound (the pool part is bounded by its rays)
  bool fractional_bound = true;
};

struct GuardBound {
  // Valid for any placement: max(witness, fractional.bound). The gap is taken against it.
  std::size_t lower = 0;
  std::string method;            // "fractional_witness", "witness" or "none" (no covered surface)
  std::size_t witness = 0;       // certified pairwise-disjoint patches
  FractionalWitness fractional;  // the fractional witness bound and its certificate
  // Valid for covers drawn from the pool only (never a bound on all placements).
  std::size_t pool_lp = 0;
  double pool_lp_value = 0.0;  // the LP optimum before rounding up
  bool pool_lp_solved = false;
  std::size_t pool = 0;         // candidates in the pool (the plan's guards included)
  std::size_t rays = 0;         // occlusion rays cast for the extra candidates
  double fractional_ms = 0.0;
  double ms = 0.0;
};

// Bounds for covering exactly the patches `result` covers (result.covered). result.guards'
// `seen` must be their visible sets (as finish_guards leaves them).
GuardBound compute_guard_bound(const Mesh& mesh, const VisibilityKernel& kernel, const FreeSpace& space,
                               const GuardResult& result, const GuardBoundOptions& options = {});

}  // namespace sightline
