#pragma once
// Guard selection: Danner & Kavraki's randomized incremental art-gallery loop (after
// González-Baños & Latombe), in 3D over surface patches.
//
//   while covered < target * reachable:
//     p = a random patch not yet guarded (and not marked unreachable)
//     draw k candidates from the region that sees p, keep the free ones that see p
//     score each by the unguarded area it sees (in parallel), keep the best as a guard
// p is seen by every valid candidate, so each round guards p and the loop ends. A patch with no
// valid candidate after a bounded number of draws is marked unreachable, never retried.
//
// Deterministic for a seed whatever the thread count: every random draw comes from
// Rng::for_item(seed, purpose, item) and all reductions run in a fixed order.
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "core/free_space/free_space.hpp"
#include "core/random.hpp"
#include "core/geometry/visibility.hpp"

namespace sightline {

// How candidates are drawn around a patch p.
enum class CandidateSampling {
  // Rays from p inside its cone; a candidate is placed on the free part of its ray (up to the
  // first hit, the range, or the workspace wall), so it sees p by construction. Surface seen
  // only through narrow gaps stays coverable.
  RayShooting,
  // The paper's plain sampling of the sphere-cone region, rejecting points without line of
  // sight to p.
  Rejection,
};

enum class CoverageStatus {
  Complete,   // the coverage target is met on the whole surface
  Partial,    // met on the reachable surface, but unreachable surface keeps the total below it
  TimeLimit,  // stopped by the time limit
  MaxGuards,  // stopped by the guard limit
};
const char* to_string(CoverageStatus status);

struct GuardOptions {
  double coverage_target = 0.99;  // of the reachable area, in (0, 1]
  std::size_t candidates = 30;    // k, candidates scored per round
  std::size_t draws_per_candidate = 8;  // bound on draws: k * this before p is unreachable
  std::size_t max_guards = std::numeric_limits<std::size_t>::max();
  double time_limit_s = std::numeric_limits<double>::infinity();
  std::uint64_t seed = 1;
  CandidateSampling sampling = CandidateSampling::RayShooting;
  bool prune = true;  // drop guards whose patches are all seen by other guards

  // Throws ParameterError naming the flag (--coverage, --candidates, --max-guards, ...).
  void validate() const;
};

struct Guard {
  Vec3 position;
  double new_area = 0.0;   // area first guarded by this guard, in guard order
  double seen_area = 0.0;  // all area this guard sees
  std::vector<std::uint32_t> seen;  // ids of every patch it sees (ascending)
};

struct GuardProgress {
  std::size_t guards;
  double covered_area;
  double reachable_area;
  double elapsed_s;
};

struct GuardResult {
  std::vector<Guard> guards;
  std::vector<std::uint8_t> covered;      // per patch: seen by some guard
  std::vector<std::uint8_t> unreachable;  // per patch: no viewpoint found (and never seen)
  double total_area = 0.0;
  double covered_area = 0.0;
  double unreachable_area = 0.0;
  CoverageStatus status = CoverageStatus::Complete;
  std::size_t rounds = 0;
  std::size_t candidates_scored = 0;
  std::size_t draws = 0;
  std::size_t rays = 0;
  std::size_t pruned = 0;
  double fraction() const { return total_area > 0 ? covered_area / total_area : 0.0; }
  double fraction_of_reachable() const {
    const double r = total_area - unreachable_area;
    return r > 0 ? covered_area / r : 0.0;
  }
};

using GuardProgressCallback = std::function<void(const GuardProgress&)>;

// The randomized loop. The kernel and free space must share one caster.
GuardResult select_guards(const VisibilityKernel& kernel, const FreeSpace& space,
                          const GuardOptions& options, const GuardProgressCallback& progress = {});

// Draws one candidate for patch `patch_id` (nullopt-like: returns false when the draw fails).
// Exposed for tests and for the sampling benchmark.
bool draw_candidate(const VisibilityKernel& kernel, const FreeSpace& space,
                    std::uint32_t patch_id, CandidateSampling sampling, Rng& rng, Vec3& out);

// Completes a result from its guards' positions: full visible sets, seen areas, coverage,
// redundancy pruning (if asked) and new areas in guard order. Shared by both selectors.
void finish_guards(const VisibilityKernel& kernel, bool prune, GuardResult& result);

// Removes the guards with the given indices (ascending; e.g. guards no path can reach). The
// surface only they saw becomes unreachable, and coverage and new areas are recomputed.
// Returns the removed guards.
std::vector<Guard> drop_guards(const PatchSet& patches, std::span<const std::uint32_t> indices,
                               GuardResult& result);

}  // namespace sightline
