#pragma once
// The 3D workspace of the covering loop (core/guards/covering_loop.hpp): elements are surface
// patches, measured by area; a candidate is a free viewpoint drawn in the sphere-cone region
// that sees the round's patch; choose() scores candidates lazily by the unguarded area they see.
#include <cstdint>
#include <span>
#include <vector>

#include "core/free_space/free_space.hpp"
#include "core/geometry/visibility.hpp"
#include "core/guards/covering_loop.hpp"
#include "core/random.hpp"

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

// Draws one candidate for patch `patch_id`; false when the draw fails. Exposed for tests and
// for the sampling benchmark.
bool draw_candidate(const VisibilityKernel& kernel, const FreeSpace& space,
                    std::uint32_t patch_id, CandidateSampling sampling, Rng& rng, Vec3& out);

class SurfaceWorkspace {
 public:
  using Candidate = Vec3;

  // The kernel and free space must share one caster and outlive this object.
  SurfaceWorkspace(const VisibilityKernel& kernel, const FreeSpace& space,
                   CandidateSampling sampling)
      : kernel_(kernel), space_(space), sampling_(sampling) {}

  std::size_t element_count() const { return kernel_.patches().count(); }
  double measure(std::uint32_t id) const { return kernel_.patches().patches[id].area; }
  double total_measure() const { return kernel_.patches().total_area; }
  std::uint64_t stream() const { return 0; }

  bool draw(std::uint32_t target, Rng& rng, Vec3& out) const {
    return draw_candidate(kernel_, space_, target, sampling_, rng, out);
  }

  // Lazy scoring: the unguarded area passing range and incidence bounds a candidate's score
  // from above, so candidates are scored in decreasing bound order and rays are cast only while
  // a bound can still beat the best exact score. Same winner as scoring them all: the highest
  // score, ties to the lowest index. counters.tests counts occlusion rays.
  std::size_t choose(std::span<const Vec3> cands, std::uint32_t target, const PatchMask& guarded,
                     std::vector<std::uint32_t>& seen, double& score,
                     LoopCounters& counters) const;

 private:
  const VisibilityKernel& kernel_;
  const FreeSpace& space_;
  CandidateSampling sampling_;
};

}  // namespace sightline
