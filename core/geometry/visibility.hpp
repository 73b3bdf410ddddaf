#pragma once
// The visibility kernel: which patches a viewpoint sees under the sensor's constraints.
// Range and incidence are culled first (touching only patches within range through the
// patch index), then one occlusion ray per surviving patch, cast in batches. With a camera pose
// (a Frustum), the culled patches are also filtered to those whose centre is in view.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/camera/frustum.hpp"
#include "core/geometry/patch_bounds.hpp"
#include "core/geometry/patches.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/sensor.hpp"
#include "core/patch_mask.hpp"

namespace sightline {

class VisibilityKernel {
 public:
  // The caster, patches and constraints must outlive the kernel. Validates the constraints.
  VisibilityKernel(const RayCaster& caster, const PatchSet& patches,
                   const SensorConstraints& constraints);
  ~VisibilityKernel();

  // Replaces `seen` with the ids (ascending) of the patches seen from v. Patches in `skip` are
  // neither tested nor returned (no rays are cast for them; fully masked runs cost nothing).
  // `rays`, if given, is increased by the number of occlusion rays cast.
  void visible_from(const Vec3& v, std::vector<std::uint32_t>& seen,
                    const PatchMask* skip = nullptr, std::size_t* rays = nullptr) const;

  // The same for a camera pose: only the patches whose centre is in the frustum (apex = v).
  void visible_from(const Frustum& view, std::vector<std::uint32_t>& seen,
                    const PatchMask* skip = nullptr, std::size_t* rays = nullptr) const;

  // Area of the patches seen from v that are not skipped.
  double visible_area(const Vec3& v, const PatchMask* skip = nullptr) const;

  // Every viewpoint's visible set, computed in parallel (results independent of threads):
  // all viewpoints are culled first, then their rays are cast in equal-sized parallel chunks,
  // so one viewpoint that sees much does not leave the other threads idle. `views`, when not
  // empty, gives each viewpoint's camera frustum (views[i].apex() == viewpoints[i]).
  std::vector<std::vector<std::uint32_t>> visible_from_each(
      std::span<const Vec3> viewpoints, const PatchMask* skip = nullptr,
      std::size_t* rays = nullptr, std::span<const Frustum> views = {}) const;

  // The two steps of visible_from, for callers that prune between them (lazy guard scoring):
  // the ids (ascending) passing range and incidence and not skipped, then those of a given
  // candidate list that are unoccluded from v (rays cast in parallel chunks).
  void candidates_from(const Vec3& v, std::vector<std::uint32_t>& out,
                       const PatchMask* skip = nullptr) const;
  void unoccluded_from(const Vec3& v, std::span<const std::uint32_t> candidates,
                       std::vector<std::uint32_t>& seen) const;

  // Range and incidence only (no occlusion): could v see patch id if nothing were in the way?
  bool within_constraints(std::uint32_t id, const Vec3& v) const;
  // The full test for one patch, occlusion included.
  bool sees(const Vec3& v, std::uint32_t id) const;
  bool sees(const Frustum& view, std::uint32_t id) const;
  // Removes from `ids` the patches whose centre is outside the frustum (the camera filter).
  void keep_in_view(const Frustum& view, std::vector<std::uint32_t>& ids) const;
  // The occlusion segment for patch id and viewpoint v: from just off the patch (on v's side)
  // to v. Precondition: within_constraints(id, v).
  Segment sight_line(std::uint32_t id, const Vec3& v) const;

  const PatchSet& patches() const { return patches_; }
  const SensorConstraints& constraints() const { return constraints_; }
  const RayCaster& caster() const { return caster_; }

 private:
  // Appends to `out` the ids passing range and incidence (and not skipped), ascending.
  void cull(const Vec3& v, const PatchMask* skip,
            std::vector<std::uint32_t>& out) const;

  // The start of patch id's sight line towards v (sight_line(id, v).from).
  Vec3 sight_origin(std::uint32_t id, const Vec3& v) const;
  // blocked[i] for the sight lines of ids[i] towards v.
  void cast(const Vec3& v, std::span<const std::uint32_t> ids, std::span<std::uint8_t> blocked) const;
  // Range and incidence for one patch, the arithmetic shared by the scalar and block paths.
  // Floats, recentred on the model (as Embree's coordinates): half the bandwidth and twice the
  // SIMD width of doubles in the culling loop; every path (batched or single) uses this test.
  bool passes(std::size_t id, float vx, float vy, float vz) const;
  // Whether v is on the side patch id's normal points to (which sight-line origin to use).
  bool front_side(std::size_t id, float vx, float vy, float vz) const;

  const RayCaster& caster_;
  const PatchSet& patches_;
  SensorConstraints constraints_;
  float max_range2_, min_range2_, cos_limit2_;
  Vec3 origin_;  // recentring offset of the float copies
  // Patch centres and normals as separate arrays, so the culling loop vectorises.
  std::vector<float> cx_, cy_, cz_, nx_, ny_, nz_;
  // Sight-line origins just off each patch, on its front and back side, in Embree's frame.
  std::vector<Vec3f> front_, back_;
  // Two-level bounds: runs of kFine patches, grouped in runs of kCoarse patches, so a query
  // touches only the runs that can pass (a range-limited query stays local).
  static constexpr std::size_t kFine = PatchMask::kRun;
  static constexpr std::size_t kCoarse = 64 * kFine;
  PatchBounds fine_;
  PatchBounds coarse_;
};

}  // namespace sightline
