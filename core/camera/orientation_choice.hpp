#pragma once
// Choosing where a camera looks from a given position: the round's target must be in view, and
// among the orientations that keep it in view the one whose frustum holds the most weight
// (unguarded visible area) wins. Occlusion does not depend on the orientation, so callers pass
// the points already known to be seen (in every direction) and their weights.
//
// The orientations tried: aiming at the target (pitch clamped to the gimbal limits), then a
// 5 x 5 grid that puts the target at up to 0.9 of each half-angle off the centre (a fixed yaw
// varies the pitch only), then one refinement step of an eighth of the angles around the best.
// Only orientations with the target in view are scored; ties go to the earlier one, so the
// choice is deterministic.
#include <optional>
#include <span>

#include <cstdint>
#include <vector>

#include "core/camera/camera_model.hpp"
#include "core/camera/frame.hpp"
#include "core/geometry/patches.hpp"

namespace sightline {

// The orientations tried first, in order: the aim at the target, then the grid around it
// (pitch clamped, a fixed yaw kept).
std::vector<Orientation> orientation_grid(const CameraModel& camera, const Vec3& to_target);
// The refinement step around `centre` (the best of the grid), in order, without centre itself.
std::vector<Orientation> orientation_refinements(const CameraModel& camera,
                                                 const Orientation& centre);

// Can some orientation within the gimbal limits see the point at offset `to_target` (target
// minus position)?
bool can_view(const CameraModel& camera, const Vec3& to_target);

// The best orientation as above; `offsets[i]` (point minus position) weighs `weights[i]`.
// nullopt when no orientation within the limits sees the target.
std::optional<Orientation> best_orientation(const CameraModel& camera, const Vec3& to_target,
                                            std::span<const Vec3> offsets,
                                            std::span<const double> weights);

// Offsets (centre minus position) and areas of patches `ids`, replacing both vectors' contents.
void patch_offsets(const PatchSet& patches, const Vec3& position,
                   std::span<const std::uint32_t> ids, std::vector<Vec3>& offsets,
                   std::vector<double>& weights);

// The same over patches: `ids` (ascending) are the patches seen from `position` in every
// direction that count (e.g. the unguarded ones), weighed by area; `target` must be kept in view.
// On success `ids` keeps only the patches whose centre is in the chosen frustum (the visibility
// kernel's camera filter gives the same set) and `area` is their area. nullopt (ids untouched)
// when no orientation within the limits sees the target.
std::optional<Orientation> aim_at_patches(const CameraModel& camera, const PatchSet& patches,
                                          const Vec3& position, std::uint32_t target,
                                          std::vector<std::uint32_t>& ids, double& area);

}  // namespace sightline
