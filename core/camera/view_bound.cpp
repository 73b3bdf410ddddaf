#include "core/camera/view_bound.hpp"

#include <algorithm>
#include <cmath>

#include "core/camera/frame.hpp"
#include "core/camera/frustum.hpp"
#include "core/camera/orientation_choice.hpp"

namespace sightline {

double best_orientation_bound(const CameraModel& camera, const Vec3& to_target,
                              std::span<const Vec3> offsets, std::span<const double> weights) {
  const double half_diagonal = 0.5 * camera.view_spread_rad();
  struct Cone {
    Vec3 axis;
    double cos_half;
  };
  std::vector<Cone> cones;
  for (const Orientation& g : orientation_grid(camera, to_target)) {
    if (!Frustum({Vec3::Zero(), g}, camera).contains_offset(to_target)) continue;
    const Vec3 axis = camera_frame(g).forward;
    double turn = 0.0;
    for (const Orientation& o : orientation_refinements(camera, g))
      turn = std::max(turn, std::acos(std::clamp(axis.dot(camera_frame(o).forward), -1.0, 1.0)));
    // A hair wider, so round-off never drops a direction the frustum test keeps.
    const double half = half_diagonal + turn + 1e-9;
    cones.push_back({axis, half >= kPi ? -2.0 : std::cos(half) - 1e-9});
  }
  if (cones.empty()) return 0.0;
  thread_local std::vector<double> norms;
  norms.resize(offsets.size());
  for (std::size_t i = 0; i < offsets.size(); ++i) norms[i] = offsets[i].norm();
  double best = 0.0;
  for (const Cone& cone : cones) {
    double sum = 0.0;
    for (std::size_t i = 0; i < offsets.size(); ++i)
      if (cone.axis.dot(offsets[i]) >= cone.cos_half * norms[i]) sum += weights[i];
    best = std::max(best, sum);
  }
  return best;
}

double view_area_bound(const CameraModel& camera, const PatchSet& patches, const Vec3& position,
                       std::uint32_t target, std::span<const std::uint32_t> ids) {
  thread_local std::vector<Vec3> offsets;
  thread_local std::vector<double> weights;
  patch_offsets(patches, position, ids, offsets, weights);
  return best_orientation_bound(camera, patches.patches[target].centre - position, offsets,
                                weights);
}

}  // namespace sightline
