#pragma once
// An upper bound, before any occlusion ray, on the weight best_orientation can find in view
// (core/camera/orientation_choice.hpp), so that lazy candidate scoring skips cameras that cannot
// win. best_orientation returns a grid orientation g with the target in view or one of g's
// refinements o, and a frustum holds only directions within its half-diagonal angle d of its
// axis. So the chosen frustum lies in the cone around g's axis of half-angle
//   d + max over o of angle(axis g, axis o),
// and the weight in view is at most the largest weight in such a cone over the grid points that
// see the target. Occlusion only removes weight, so this also bounds the score of the
// orientation chosen among the unoccluded points.
#include <cstdint>
#include <span>
#include <vector>

#include "core/camera/camera_model.hpp"
#include "core/geometry/patches.hpp"

namespace sightline {

// `offsets[i]` (point minus position) weighs `weights[i]` >= 0. 0 when no grid orientation sees
// the target (best_orientation finds none).
double best_orientation_bound(const CameraModel& camera, const Vec3& to_target,
                              std::span<const Vec3> offsets, std::span<const double> weights);

// The same over patches `ids` seen from `position` (e.g. the unguarded ones passing range and
// incidence), weighed by area.
double view_area_bound(const CameraModel& camera, const PatchSet& patches, const Vec3& position,
                       std::uint32_t target, std::span<const std::uint32_t> ids);

}  // namespace sightline
