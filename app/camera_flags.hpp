#pragma once
// The camera flags: --fov or --camera FILE (with --gsd), and for `plan` the gimbal limits
// (--pitch-range, --yaw free|fixed:DEG). Without --fov and --camera the sensor stays
// omnidirectional. Floor plans take a sector instead: --fov H (one angle in (0, 360]) and
// --yaw free|fixed:DEG for the heading.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/setting.hpp"

#include "core/camera/camera_model.hpp"
#include "core/camera/optics.hpp"
#include "core/geometry/sensor.hpp"
#include "core/planar/sector.hpp"

namespace sightline::app {

struct CameraFlags {
  std::optional<std::string> fov;          // "H,V" degrees ("H" for floor plans)
  std::optional<std::string> camera_file;  // optics TOML
  std::optional<double> gsd;               // mm per pixel
  std::optional<std::string> pitch_range;  // "MIN,MAX" degrees
  std::string yaw = "free";                // free | fixed:DEG

  // fov, camera, gsd; with `gimbal` also pitch_range and yaw (rows in camera_flags.cpp).
  static const std::vector<Setting<CameraFlags>>& settings(bool gimbal);
  void add_to(CLI::App& sub, bool gimbal) { add_settings(sub, settings(gimbal), *this); }

  // The camera model (nullopt: omnidirectional). With --gsd, lowers sensor.max_range to the
  // range the optics allow for it. Throws ParameterError naming the setting, InputError for a bad
  // camera file.
  std::optional<CameraModel> model(SensorConstraints& sensor) const;
  // The floor-plan sector (nullopt: omnidirectional). Throws ParameterError naming the setting;
  // --camera, --gsd and --pitch-range are refused (they describe a rectangular sensor).
  std::optional<PlanarSector> sector() const;
};

// One line describing a floor-plan sector, e.g. "sector 90 deg, heading free".
std::string describe(const PlanarSector& sector);

// One line describing a camera for logs and reports, e.g.
// "84 x 62 deg, pitch -90..30, yaw free, 2 mm/px up to 7.3 m (DJI ...)".
std::string describe(const CameraModel& camera, const SensorConstraints& sensor);

}  // namespace sightline::app
