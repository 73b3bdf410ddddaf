#pragma once
// Planar guard selection: the paper's Section 2.1 loop, mirroring core/guards/guard_selection.hpp
// (same statuses, options and determinism) over boundary pieces instead of surface patches.
//
//   while covered < target * reachable length:
//     p = a random piece not yet guarded (and not marked unreachable)
//     draw candidates from the region that sees p: rays from p's midpoint inside its
//       incidence wedge, a candidate placed area-uniformly on the free part of its ray (up to
//       the first wall, the range, minus the clearance) - disc ∩ wedge ∩ visibility polygon
//     score the first k valid candidates (in parallel) by the unguarded length they see
//     keep the best as a guard
// p is seen by every valid candidate, so each round guards p and the loop terminates. A piece
// with no valid candidate after k * draws_per_candidate draws is marked unreachable and never
// retried. Walls with inspect = false have no pieces, so they never need covering.
//
// Deterministic for a seed whatever the thread count: every draw comes from
// Rng::for_item(seed, purpose, item) and reductions run in index order.
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "core/guards/guard_selection.hpp"  // CoverageStatus, shared with the 3D planner
#include "core/planar/visibility.hpp"
#include "core/random.hpp"

namespace sightline {

struct PlanarGuardOptions {
  double coverage_target = 0.99;        // of the reachable length, in (0, 1]
  std::size_t candidates = 30;          // k, candidates scored per round
  std::size_t draws_per_candidate = 8;  // bound on draws: k * this before p is unreachable
  std::size_t max_guards = std::numeric_limits<std::size_t>::max();
  double time_limit_s = std::numeric_limits<double>::infinity();
  std::uint64_t seed = 1;
  double clearance = 0.0;  // metres; guards keep at least this distance from every wall
  bool prune = true;       // drop guards whose pieces are all seen by other guards

  // Throws ParameterError naming the flag (--coverage, --candidates, --max-guards, ...).
  void validate() const;
};

struct PlanarGuard {
  Vec2 position;
  double new_length = 0.0;          // length first guarded by this guard, in guard order
  double seen_length = 0.0;         // all length this guard sees
  std::vector<std::uint32_t> seen;  // ids of every piece it sees (ascending)
};

struct PlanarGuardResult {
  std::vector<PlanarGuard> guards;
  std::vector<std::uint8_t> covered;      // per piece: seen by some guard
  std::vector<std::uint8_t> unreachable;  // per piece: no viewpoint found (and never seen)
  double total_length = 0.0;
  double covered_length = 0.0;
  double unreachable_length = 0.0;
  CoverageStatus status = CoverageStatus::Complete;
  std::size_t rounds = 0;
  std::size_t candidates_scored = 0;
  std::size_t draws = 0;
  std::size_t sight_tests = 0;
  std::size_t pruned = 0;
  double fraction() const { return total_length > 0 ? covered_length / total_length : 0.0; }
  double fraction_of_reachable() const {
    const double r = total_length - unreachable_length;
    return r > 0 ? covered_length / r : 0.0;
  }
};

struct PlanarGuardProgress {
  std::size_t guards;
  double covered_length;
  double reachable_length;
  double elapsed_s;
};
using PlanarGuardProgressCallback = std::function<void(const PlanarGuardProgress&)>;

// The randomized loop.
PlanarGuardResult select_planar_guards(const PlanarVisibility& kernel,
                                       const PlanarGuardOptions& options,
                                       const PlanarGuardProgressCallback& progress = {});

// Draws one candidate for piece `id` by ray shooting; false when the draw fails.
bool draw_planar_candidate(const PlanarVisibility& kernel, std::uint32_t id, double clearance,
                           Rng& rng, Vec2& out);

// Completes a result from its guards' positions: visible sets, seen lengths, coverage,
// redundancy pruning (if asked) and new lengths in guard order.
void finish_planar_guards(const PlanarVisibility& kernel, bool prune, PlanarGuardResult& result);

}  // namespace sightline
