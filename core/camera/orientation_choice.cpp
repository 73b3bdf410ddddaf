#include "core/camera/orientation_choice.hpp"

#include <algorithm>
#include <vector>

#include "core/camera/frustum.hpp"

namespace sightline {
namespace {

constexpr double kGrid[] = {0.0, -0.45, 0.45, -0.9, 0.9};

Orientation clamped(const CameraModel& camera, double yaw_deg, double pitch_deg) {
  const double yaw = camera.fixed_yaw_deg ? *camera.fixed_yaw_deg : yaw_deg;
  return {wrap_yaw_deg(yaw), std::clamp(pitch_deg, camera.pitch_min_deg, camera.pitch_max_deg)};
}

bool sees_target(const CameraModel& camera, const Orientation& o, const Vec3& to_target) {
  return Frustum({Vec3::Zero(), o}, camera).contains_offset(to_target);
}

}  // namespace

std::vector<Orientation> orientation_grid(const CameraModel& camera, const Vec3& to_target) {
  const Orientation aim = orientation_towards(to_target);
  const double half_h = camera.fov_h_deg / 2.0, half_v = camera.fov_v_deg / 2.0;
  std::vector<Orientation> out;
  for (double t : kGrid) {
    for (double s : kGrid) {
      if (camera.fixed_yaw_deg && s != 0.0) continue;
      out.push_back(clamped(camera, aim.yaw_deg + s * half_h, aim.pitch_deg + t * half_v));
    }
  }
  return out;
}

std::vector<Orientation> orientation_refinements(const CameraModel& camera,
                                                 const Orientation& centre) {
  const double step_h = camera.fov_h_deg / 8.0, step_v = camera.fov_v_deg / 8.0;
  std::vector<Orientation> out;
  for (int t = -1; t <= 1; ++t) {
    for (int s = -1; s <= 1; ++s) {
      if ((s == 0 && t == 0) || (camera.fixed_yaw_deg && s != 0)) continue;
      out.push_back(clamped(camera, centre.yaw_deg + s * step_h, centre.pitch_deg + t * step_v));
    }
  }
  return out;
}

bool can_view(const CameraModel& camera, const Vec3& to_target) {
  for (const Orientation& o : orientation_grid(camera, to_target))
    if (sees_target(camera, o, to_target)) return true;
  return false;
}

std::optional<Orientation> best_orientation(const CameraModel& camera, const Vec3& to_target,
                                            std::span<const Vec3> offsets,
                                            std::span<const double> weights) {
  std::optional<Orientation> best;
  double best_score = -1.0;
  auto consider = [&](const Orientation& o) {
    const Frustum view({Vec3::Zero(), o}, camera);
    if (!view.contains_offset(to_target)) return;
    double score = 0.0;
    for (std::size_t i = 0; i < offsets.size(); ++i)
      if (view.contains_offset(offsets[i])) score += weights[i];
    if (score > best_score) best_score = score, best = o;
  };
  for (const Orientation& o : orientation_grid(camera, to_target)) consider(o);
  if (!best) return best;
  for (const Orientation& o : orientation_refinements(camera, *best)) consider(o);
  return best;
}

void patch_offsets(const PatchSet& patches, const Vec3& position,
                   std::span<const std::uint32_t> ids, std::vector<Vec3>& offsets,
                   std::vector<double>& weights) {
  offsets.clear();
  weights.clear();
  for (auto id : ids) {
    offsets.push_back(patches.patches[id].centre - position);
    weights.push_back(patches.patches[id].area);
  }
}

std::optional<Orientation> aim_at_patches(const CameraModel& camera, const PatchSet& patches,
                                          const Vec3& position, std::uint32_t target,
                                          std::vector<std::uint32_t>& ids, double& area) {
  thread_local std::vector<Vec3> offsets;
  thread_local std::vector<double> weights;
  patch_offsets(patches, position, ids, offsets, weights);
  const auto view =
      best_orientation(camera, patches.patches[target].centre - position, offsets, weights);
  if (!view) return view;
  const Frustum frustum({position, *view}, camera);
  std::size_t kept = 0;
  area = 0.0;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (!frustum.contains(patches.patches[ids[i]].centre)) continue;
    area += weights[i];
    ids[kept++] = ids[i];
  }
  ids.resize(kept);
  return view;
}

}  // namespace sightline
