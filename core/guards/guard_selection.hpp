#pragma once
// Guard selection in 3D: the paper's loop (core/guards/covering_loop.hpp) over surface patches.
// Candidates are drawn in the sphere-cone region that sees the round's patch and must be free;
// they are scored by the unguarded area they see, lazily (bounds first, rays only while a bound
// can still win).
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "core/camera/camera_model.hpp"
#include "core/camera/frame.hpp"
#include "core/free_space/free_space.hpp"
#include "core/geometry/visibility.hpp"
#include "core/guards/cover_resolve.hpp"
#include "core/guards/coverage_result.hpp"
#include "core/guards/covering_loop.hpp"
#include "core/guards/greedy_multicover.hpp"
#include "core/guards/guard_merge.hpp"
#include "core/guards/improve_options.hpp"
#include "core/guards/multiview_demand.hpp"
#include "core/guards/surface_workspace.hpp"
#include "core/guards/view_demand.hpp"
#include "core/guards/view_merge.hpp"
#include "core/guards/view_prune.hpp"
#include "core/random.hpp"

namespace sightline {

// The loop's options (coverage target of the reachable area, k, limits, seed) and how
// candidates are drawn. What runs after the loop is ImproveOptions
// (core/guards/improve_options.hpp).
struct GuardOptions : CoveringOptions {
  CandidateSampling sampling = CandidateSampling::RayShooting;
  CandidateScoring scoring = CandidateScoring::Estimate;
  // A camera: guards are poses and see only inside their frustum. nullopt: omnidirectional.
  std::optional<CameraModel> camera;
  // With reachable free space: classify the patches no reachable viewpoint sees before the
  // loop (core/guards/unreachable_patches.hpp) instead of one per round after failed draws.
  bool classify_unreachable = true;
  // Candidates must also pass this (thread-safe; empty: none), e.g. "a path reaches it".
  std::function<bool(const Vec3&)> accept;
  // Photogrammetry coverage (core/guards/view_demand.hpp): K views per point and, K >= 2, a
  // pair within the triangulation angles. K = 1 is the single-view loop, unchanged; K >= 2
  // runs the covering loop with core/guards/multiview_demand.hpp (no re-solve, no pair merge).
  MultiViewRule views;
  // K >= 2: views already taken (e.g. the guards kept when surface is handed back), counted
  // towards every patch's demand before the loop; they must outlive the call.
  std::vector<PriorView> prior_views;
};

struct Guard {
  Vec3 position;
  Orientation view;                 // where the camera looks (with a camera only)
  double new_area = 0.0;            // area first guarded by this guard, in guard order
  double seen_area = 0.0;           // all area this guard sees
  std::vector<std::uint32_t> seen;  // ids of every patch it sees (ascending)
};

using GuardProgress = CoverProgress;  // covered and reachable are areas, m^2

template <>
struct CoverageElement<Guard> {
  static constexpr double Guard::*new_measure = &Guard::new_area;
  static constexpr double Guard::*seen_measure = &Guard::seen_area;
};

// Measures are areas (m^2); elements are the plan's patches.
struct GuardResult : CoverageResult<Guard> {
  std::size_t rays = 0;
  ResolveStats resolve;  // the cover re-solve (pool 0: not run)
  MergeStats merge;      // the pair merge (before 0: not run)
  // Views per point (tally_guard_views); with K >= 2 the coverage that counts.
  ViewCoverage views;
  ViewPruneStats view_prune;   // K >= 2: guards pruned and dropped into the slack
  MulticoverStats multicover;  // K >= 2: greedy multicover over the loop's candidates
  ViewMergeStats view_merge;   // K >= 2: pair merges and relocations after it
  double given_up_area = 0.0;  // K >= 2: surface the loop gave up on (seen, never paired)
  // The fraction meeting the plan's rule: K >= 2 views and a pair, else fraction().
  double rule_fraction() const { return views.rule.multiview() ? views.fraction() : fraction(); }
  double rule_fraction_of_reachable() const {
    if (!views.rule.multiview()) return fraction_of_reachable();
    const double r = total_measure - unreachable_measure;
    return r > 0 ? views.met_area / r : 0.0;
  }
};

using GuardProgressCallback = CoverProgressCallback;

// The randomized loop, then the improvement steps `improve` asks for (pruning, the re-solve,
// the merges). The kernel and free space must share one caster.
GuardResult select_guards(const VisibilityKernel& kernel, const FreeSpace& space,
                          const GuardOptions& options, const ImproveOptions& improve = {},
                          const GuardProgressCallback& progress = {});

// Completes a result from its guards' positions (poses, with a camera): full visible sets, seen
// areas, coverage, redundancy pruning (if asked) and new areas in guard order. Shared by both
// selectors.
void finish_guards(const VisibilityKernel& kernel, bool prune, GuardResult& result,
                   const CameraModel* camera = nullptr);

// Views per point of the result's guards (full visible sets) under `rule`, into result.views.
void tally_guard_views(const PatchSet& patches, const MultiViewRule& rule, GuardResult& result);

// Removes the guards with the given indices (ascending; e.g. guards no path can reach) by
// CoverageResult::drop: the surface only they saw becomes unreachable, and coverage and new
// areas are re-tallied from the kept guards' visible sets. Returns the removed guards.
std::vector<Guard> drop_guards(const PatchSet& patches, std::span<const std::uint32_t> indices,
                               GuardResult& result);

}  // namespace sightline
