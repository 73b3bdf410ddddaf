#pragma once
// The 3D workspace of the covering loop (core/guards/covering_loop.hpp): elements are surface
// patches, measured by area; a candidate is a free viewpoint drawn in the sphere-cone region
// that sees the round's patch; choose() scores candidates lazily by the unguarded area they see.
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "core/camera/camera_model.hpp"
#include "core/camera/frame.hpp"
#include "core/free_space/free_space.hpp"
#include "core/geometry/visibility.hpp"
#include "core/guards/cover_resolve.hpp"
#include "core/guards/covering_loop.hpp"
#include "core/guards/view_demand.hpp"
#include "core/guards/view_region.hpp"
#include "core/random.hpp"

namespace sightline {

// How candidates are drawn around a patch p.
enum class CandidateSampling {
  // Rays from p inside its cone; a candidate is placed on the part of its ray that is usable
  // (view_ray_span: inside the workspace box, before the first hit and within range) and kept
  // when it is free (reachable), so it sees p by construction. Surface seen only through narrow gaps stays
  // coverable, and a patch outside the workspace box (a flight band above a structure) too.
  RayShooting,
  // The paper's plain sampling of the sphere-cone region, rejecting points without line of
  // sight to p.
  Rejection,
};

// The part [lo, hi] of the view ray from patch `patch_id` along unit direction d (inside the
// patch's cone) where a viewpoint may sit, before voxels: at least min_range and the
// clearance from the patch, within the range (capped at the farthest workspace corner),
// inside the workspace box (the ray is clipped where it enters and where it leaves it, so the
// patch itself may lie outside) and before the first surface it meets (less the clearance).
// Sets `origin` (just off the patch on d's side; lo and hi are distances along d from it).
// False when nothing is left.
bool view_ray_span(const VisibilityKernel& kernel, const FreeSpace& space, std::uint32_t patch_id,
                   const Vec3& d, Vec3& origin, double& lo, double& hi);

// The view region of a patch for candidate draws: the sensor's, with an unlimited range capped
// at the farthest workspace corner.
ViewRegion candidate_view_region(const VisibilityKernel& kernel, const FreeSpace& space,
                                 std::uint32_t patch_id);

// Draws one candidate for patch `patch_id`; false when the draw fails. Exposed for tests and
// for the sampling benchmark.
bool draw_candidate(const VisibilityKernel& kernel, const FreeSpace& space,
                    std::uint32_t patch_id, CandidateSampling sampling, Rng& rng, Vec3& out);

// How choose() ranks a round's candidates.
enum class CandidateScoring {
  // Estimate, then verify: every candidate's new area is estimated from a stratified sample
  // of its cull set (core/guards/score_estimate.hpp, kEstimateSamples rays); the exact visible
  // set is computed for the best estimate, then, in estimate order, for up to two more whose
  // estimate plus one standard error still beats the best exact score so far (close calls);
  // the best exact score wins.
  Estimate,
  // Exact visible sets, computed lazily in decreasing cull-bound order (the reference).
  Exact,
};

class SurfaceWorkspace {
 public:
  // A position and, with a camera, the orientation choose() gives it (unused without one).
  using Candidate = Pose;
  static constexpr std::size_t kEstimateSamples = 1024;

  // The kernel and free space must share one caster and outlive this object; so must the
  // camera, when given (nullptr: the omnidirectional sensor). `seed` keys the estimates' sample
  // streams (with the round's target patch, which no later round repeats).
  SurfaceWorkspace(const VisibilityKernel& kernel, const FreeSpace& space,
                   CandidateSampling sampling,
                   CandidateScoring scoring = CandidateScoring::Estimate, std::uint64_t seed = 1,
                   const CameraModel* camera = nullptr);

  // Every choose() appends each candidate with its score (core/guards/cover_resolve.hpp) to
  // `out` (nullptr: no record). Rounds are numbered by choose() calls.
  void record_scores(std::vector<ScoredCandidate>* out) { record_ = out; }
  // Every choose_for_demand() appends its round's candidates to `out` (nullptr: no record),
  // posed as scored, or, with a camera, aimed at the round's target when never scored.
  void record_pool(std::vector<Pose>* out) { pool_ = out; }
  // Draws must also pass `accept` (thread-safe; empty: no filter), e.g. "a path reaches it".
  void accept_only(std::function<bool(const Vec3&)> accept) { accept_ = std::move(accept); }

  std::size_t element_count() const { return kernel_.patches().count(); }
  double measure(std::uint32_t id) const { return kernel_.patches().patches[id].area; }
  double total_measure() const { return kernel_.patches().total_area; }
  std::uint64_t stream() const { return 0; }
  const VisibilityKernel& kernel() const { return kernel_; }

  // A position as draw_candidate gives; with a camera, one from which some orientation within
  // the gimbal limits has target in view.
  bool draw(std::uint32_t target, Rng& rng, Pose& out) const;

  // The unguarded area passing range and incidence bounds a candidate's score from above, so
  // candidates are taken in decreasing bound order and those whose bound cannot beat the best
  // score found (exact, or an estimate less two standard errors) are never cast. Exact scoring
  // returns the highest score, ties to the lowest index; estimated scoring the highest exact
  // score among the verified candidates (see CandidateScoring). `seen` is always the winner's
  // exact unguarded visible set. counters.tests counts occlusion rays; candidates_scored the
  // candidates whose exact set was computed.
  // With a camera, scoring is exact (the estimates know no orientation): a candidate's score is
  // that of its best orientation (aim_at_patches over the unguarded patches it sees in every
  // direction: occlusion does not depend on where the camera looks), written into the
  // candidate; patches beyond the FOV's spread from the target are dropped first, and a
  // candidate the cull bound keeps is cast only if the most area a frustum the choice can
  // return may hold (core/camera/view_bound.hpp) can still win.
  std::size_t choose(std::span<Pose> cands, std::uint32_t target, const PatchMask& guarded,
                     std::vector<std::uint32_t>& seen, double& score,
                     LoopCounters& counters) const;

  // The multi-view round (core/guards/multiview_demand.hpp): choose() with another weight. Over
  // the patches not in `met`, a candidate scores the demand it would meet (sum of area x units
  // added / units, core/guards/view_demand.hpp; the units need no rays) and must add to the
  // target's. The same code as choose() ranks, bounds, estimates, verifies and breaks ties; with
  // a camera the orientation maximises the demand met. `seen` is the winner's whole visible set
  // among the patches not in `met` (a view that meets nothing now may pair with a later one);
  // counters as choose().
  std::size_t choose_for_demand(std::span<Pose> cands, std::uint32_t target, const PatchMask& met,
                                const ViewDemand& demand, std::vector<std::uint32_t>& seen,
                                double& score, LoopCounters& counters) const;

 private:
  // A round's candidates and what each could add: the unsettled patches it culls (range,
  // incidence; with a camera, within the view spread of the target), ascending, and their
  // weights: areas for one view (`weight` empty), the demand a view would meet otherwise (a
  // patch it would add nothing to is left out). bound: the sum of a candidate's weights, which
  // no exact score exceeds.
  struct Reach {
    std::vector<std::vector<std::uint32_t>> ids;
    std::vector<std::vector<double>> weight;
    std::vector<double> bound;
    // The weights of `sub`, an ascending subset of ids[c].
    void weights(std::size_t c, std::span<const std::uint32_t> sub, const std::vector<double>& area,
                 std::vector<double>& out) const;
  };
  // demand: nullptr for one view.
  Reach reach(std::span<const Pose> cands, std::uint32_t target, const PatchMask& settled,
              const ViewDemand* demand) const;
  // The round's choice over `r`, one code for both kinds (see choose()); records the scores or
  // the pool when asked. `salt` keys the estimates' streams.
  std::size_t choose_from(std::span<Pose> cands, std::uint32_t target, Reach& r, std::uint64_t salt,
                          std::vector<std::uint32_t>& seen, double& score,
                          LoopCounters& counters) const;
  std::size_t choose_estimated(std::span<Pose> cands, std::uint32_t target, Reach& r,
                               std::uint64_t salt, std::vector<std::uint32_t>& seen, double& score,
                               LoopCounters& counters, std::vector<double>& scores) const;
  std::size_t choose_exact(std::span<Pose> cands, std::uint32_t target, Reach& r,
                           std::vector<std::uint32_t>& seen, double& score, LoopCounters& counters,
                           std::vector<double>& scores, std::vector<std::uint8_t>& posed) const;

  const VisibilityKernel& kernel_;
  const FreeSpace& space_;
  CandidateSampling sampling_;
  CandidateScoring scoring_;
  std::uint64_t seed_;
  const CameraModel* camera_;
  // Appends the round's candidates with their scores (0: never scored past the bound).
  void record(std::span<const Pose> cands, std::span<const double> scores) const;

  std::vector<ScoredCandidate>* record_ = nullptr;
  std::vector<Pose>* pool_ = nullptr;
  std::function<bool(const Vec3&)> accept_;
  std::vector<double> area_;  // per patch, contiguous (the sampling pass reads it by id)
};

}  // namespace sightline
