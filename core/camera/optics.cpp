#include "core/camera/optics.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/error.hpp"
#include "core/math.hpp"

namespace sightline {
namespace {

double pixel_pitch_mm(const Optics& o) {
  return std::max(o.sensor_width_mm / o.image_width_px, o.sensor_height_mm / o.image_height_px);
}

}  // namespace

void Optics::validate() const {
  const std::pair<const char*, double> keys[] = {{"sensor_width_mm", sensor_width_mm},
                                                 {"sensor_height_mm", sensor_height_mm},
                                                 {"focal_length_mm", focal_length_mm},
                                                 {"image_width_px", image_width_px},
                                                 {"image_height_px", image_height_px}};
  for (const auto& [key, value] : keys) {
    if (!std::isfinite(value) || !(value > 0.0)) {
      throw ParameterError(std::string("camera ") + key,
                           "must be a positive number (got " + std::to_string(value) + ")");
    }
  }
}

double Optics::fov_h_deg() const {
  return rad_to_deg(2.0 * std::atan(sensor_width_mm / (2.0 * focal_length_mm)));
}

double Optics::fov_v_deg() const {
  return rad_to_deg(2.0 * std::atan(sensor_height_mm / (2.0 * focal_length_mm)));
}

double Optics::range_for_gsd(double gsd_mm_per_px) const {
  return gsd_mm_per_px * focal_length_mm / pixel_pitch_mm(*this) / 1000.0;
}

double Optics::gsd_at(double distance_m) const {
  return distance_m * 1000.0 * pixel_pitch_mm(*this) / focal_length_mm;
}

}  // namespace sightline
