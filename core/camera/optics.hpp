#pragma once
// A camera's optics as datasheets give them, and what follows: the field of view and the
// range at which one pixel covers a ground sample distance (GSD) on a surface seen head-on.
//   FOV_h = 2 atan(sensor_width / (2 focal)),  FOV_v likewise with the height;
//   GSD at distance D = D * pixel_pitch / focal, pixel_pitch = sensor_width / image_width, so
//   the range for a GSD g is g * focal / pixel_pitch, using the coarser of the two pitches.
#include <string>

namespace sightline {

struct Optics {
  std::string name;
  double sensor_width_mm = 0.0;
  double sensor_height_mm = 0.0;
  double focal_length_mm = 0.0;
  double image_width_px = 0.0;
  double image_height_px = 0.0;

  // Throws ParameterError naming the key (all must be positive and finite).
  void validate() const;
  double fov_h_deg() const;
  double fov_v_deg() const;
  // Metres from which one pixel covers gsd_mm_per_px millimetres, head-on.
  double range_for_gsd(double gsd_mm_per_px) const;
  // Millimetres per pixel at distance metres, head-on.
  double gsd_at(double distance_m) const;
};

}  // namespace sightline
