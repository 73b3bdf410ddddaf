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

#include "core/guards/coverage_result.hpp"
#include "core/guards/covering_loop.hpp"
#include "core/guards/improve_options.hpp"
#include "core/planar/sector.hpp"
#include "core/planar/visibility.hpp"
#include "core/random.hpp"

namespace sightline {

// The loop's options (coverage target of the reachable length, k, limits, seed) and the
// clearance guards keep.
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

template <>
struct CoverageElement<PlanarGuard> {
  static constexpr double PlanarGuard::*new_measure = &PlanarGuard::new_length;
  static constexpr double PlanarGuard::*seen_measure = &PlanarGuard::seen_length;
};

// Measures are lengths (m); elements are the plan's wall pieces.
struct PlanarGuardResult : CoverageResult<PlanarGuard> {
  std::size_t sight_tests = 0;
};

using PlanarGuardProgress = CoverProgress;  // covered and reachable are lengths, m
using PlanarGuardProgressCallback = CoverProgressCallback;

// The randomized loop, then redundancy pruning if improve.prune (the planar loop has no
// re-solve or merge).
PlanarGuardResult select_planar_guards(const PlanarVisibility& kernel,
                                       const PlanarGuardOptions& options,
                                       const ImproveOptions& improve = {},
                                       const PlanarGuardProgressCallback& progress = {});

// Draws one candidate for piece `id` by ray shooting; false when the draw fails.
bool draw_planar_candidate(const PlanarVisibility& kernel, std::uint32_t id, double clearance,
                           Rng& rng, Vec2& out);

// Completes a result from its guards' positions (and headings, with a sector): visible sets,
// seen lengths, coverage, redundancy pruning (if asked) and new lengths in guard order.
void finish_planar_guards(const PlanarVisibility& kernel, bool prune, PlanarGuardResult& result,
                          const PlanarSector* sector = nullptr);

}  // namespace sightline
