#include "core/camera/camera_model.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/math.hpp"

namespace sightline {

void CameraModel::validate() const {
  for (double a : {fov_h_deg, fov_v_deg}) {
    if (!std::isfinite(a) || !(a > 0.0) || !(a < 180.0)) {
      throw ParameterError(
          "fov", "each angle must be in (0, 180) degrees (got " + std::to_string(a) + ")");
    }
  }
  if (!std::isfinite(pitch_min_deg) || !std::isfinite(pitch_max_deg) || pitch_min_deg < -90.0 ||
      pitch_max_deg > 90.0 || pitch_min_deg > pitch_max_deg) {
    throw ParameterError("pitch_range", "needs -90 <= MIN <= MAX <= 90 degrees");
  }
  if (fixed_yaw_deg && !std::isfinite(*fixed_yaw_deg)) {
    throw ParameterError("yaw", "fixed yaw must be a finite number of degrees");
  }
  if (gsd_mm_per_px && (!std::isfinite(*gsd_mm_per_px) || !(*gsd_mm_per_px > 0.0))) {
    throw ParameterError("gsd", "must be a positive number of millimetres per pixel");
  }
}

double CameraModel::tan_half_h() const { return std::tan(deg_to_rad(fov_h_deg) / 2.0); }
double CameraModel::tan_half_v() const { return std::tan(deg_to_rad(fov_v_deg) / 2.0); }

double CameraModel::view_spread_rad() const {
  return 2.0 * std::atan(std::hypot(tan_half_h(), tan_half_v()));
}

double frustum_marker_length(double max_range, double scene_diagonal) {
  return 0.5 * std::min(max_range, 0.25 * scene_diagonal);
}

}  // namespace sightline
