#pragma once
// Planar guard selection: the paper's Section 2.1 loop (core/guards/covering_loop.hpp, the same
// code as in 3D) over boundary pieces instead of surface patches. Candidates for a piece p are
// drawn by rays from p's midpoint inside its incidence wedge, placed area-uniformly on the free
// part of the ray (up to the first wall, the range, minus the clearance): disc ∩ wedge ∩
// visibility polygon. Every valid candidate is scored exactly by the unguarded length it sees.
// Walls with inspect = false have no pieces, so they never need covering.
// With a sector (a floor-plan camera), a candidate is a position and a heading: the heading is
// chosen per candidate by core/planar/heading_choice.hpp over the unguarded pieces it sees, the
// round's piece always in view; with a fixed heading, draws whose piece is outside it fail.
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "core/guards/covering_loop.hpp"
#include "core/planar/sector.hpp"
#include "core/planar/visibility.hpp"
#include "core/random.hpp"

namespace sightline {

// The loop's options (coverage target of the reachable length, k, limits, seed, pruning) and
// the clearance guards keep.
struct PlanarGuardOptions : CoveringOptions {
  double clearance = 0.0;  // metres; guards keep at least this distance from every wall
  std::optional<PlanarSector> sector;  // nullopt: omnidirectional guards

  // The loop's checks, clearance and the sector's; throws ParameterError naming the setting.
  void validate() const;
};

struct PlanarGuard {
  Vec2 position;
  double heading_deg = 0.0;         // with a sector only: where it looks, from +x towards +y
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

using PlanarGuardProgress = CoverProgress;  // covered and reachable are lengths, m
using PlanarGuardProgressCallback = CoverProgressCallback;

// The randomized loop.
PlanarGuardResult select_planar_guards(const PlanarVisibility& kernel,
                                       const PlanarGuardOptions& options,
                                       const PlanarGuardProgressCallback& progress = {});

// Draws one candidate for piece `id` by ray shooting; false when the draw fails.
bool draw_planar_candidate(const PlanarVisibility& kernel, std::uint32_t id, double clearance,
                           Rng& rng, Vec2& out);

// Completes a result from its guards' positions (and headings, with a sector): visible sets,
// seen lengths, coverage, redundancy pruning (if asked) and new lengths in guard order.
void finish_planar_guards(const PlanarVisibility& kernel, bool prune, PlanarGuardResult& result,
                          const PlanarSector* sector = nullptr);

}  // namespace sightline
