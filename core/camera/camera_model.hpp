#pragma once
// A camera on a gimbal: a rectangular field of view (full angles), pitch limits, and a free or
// fixed yaw. Plans without a camera model keep the omnidirectional sensor of the paper.
#include <optional>
#include <string>

namespace sightline {

struct CameraModel {
  double fov_h_deg = 84.0;  // full horizontal angle, (0, 180)
  double fov_v_deg = 62.0;  // full vertical angle, (0, 180)
  double pitch_min_deg = -90.0;  // gimbal limits, -90 <= min <= max <= 90
  double pitch_max_deg = 30.0;
  std::optional<double> fixed_yaw_deg;  // nullopt: the yaw is chosen per guard
  // For reports only (the planner uses the range it implies, already in SensorConstraints).
  std::optional<double> gsd_mm_per_px;
  std::string name;  // e.g. the camera file's `name`; empty when given by --fov

  // Throws ParameterError naming the setting (--fov, --pitch-range, --yaw).
  void validate() const;
  double tan_half_h() const;
  double tan_half_v() const;
  // The largest angle between two directions both in view (twice the half-diagonal angle),
  // radians: with a target in view, every point in view lies within this angle of it.
  double view_spread_rad() const;
};

// The depth of the frustum pyramid drawn for a guard in pictures and exports: a fraction of the
// range (or of the scene's size when the range is unlimited or large), so it shows where the
// photo looks without cluttering the picture.
double frustum_marker_length(double max_range, double scene_diagonal);

}  // namespace sightline
