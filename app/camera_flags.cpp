#include "app/camera_flags.hpp"

#include <cmath>
#include <cstdio>

#include "app/cli_util.hpp"
#include "core/error.hpp"
#include "io/camera_file.hpp"

namespace sightline::app {
namespace {

// --yaw: nullopt for "free", the angle for "fixed:DEG".
std::optional<double> parse_yaw(const std::string& yaw) {
  if (yaw == "free") return std::nullopt;
  const std::string prefix = "fixed:";
  if (yaw.rfind(prefix, 0) != 0) throw ParameterError("yaw", "must be free or fixed:DEG");
  return parse_numbers(yaw.substr(prefix.size()), 1, "yaw")[0];
}

}  // namespace

const std::vector<Setting<CameraFlags>>& CameraFlags::settings(bool gimbal) {
  using C = CameraFlags;
  static const std::vector<Setting<C>> all = {
      {.key = "fov",
       .slot = member(&C::fov),
       .help = "Camera field of view H,V in degrees (full angles); floor plans: one angle H in "
               "(0, 360], a sector; default: omnidirectional sensor",
       .numbers = true,
       .excludes = "camera",
       .mesh = Record::WhenSet,
       .floor = Record::WhenSet},
      {.key = "camera",
       .slot = member(&C::camera_file),
       .help = "Camera optics TOML (sensor_width_mm, sensor_height_mm, focal_length_mm, "
               "image_width_px, image_height_px): gives the FOV"},
      {.key = "gsd",
       .slot = member(&C::gsd),
       .help = "Ground sample distance needed, mm per pixel (with --camera): caps the range",
       .range = above(0.0)},
      {.key = "pitch_range",
       .slot = member(&C::pitch_range),
       .help = "Gimbal pitch limits MIN,MAX in degrees from the horizontal (default -90,30)",
       .numbers = true,
       .mesh = Record::WhenSet},
      {.key = "yaw",
       .slot = member(&C::yaw),
       .help = "Camera yaw (floor plans: the sector's heading): free (default) or fixed:DEG "
               "(from +x towards +y)",
       .mesh = Record::WhenChanged,
       .floor = Record::WhenChanged},
  };
  // Without the gimbal (visibility: the pose is given), the first three.
  static const std::vector<Setting<C>> optics(all.begin(), all.begin() + 3);
  return gimbal ? all : optics;
}

std::optional<CameraModel> CameraFlags::model(SensorConstraints& sensor) const {
  if (!fov && !camera_file) {
    if (gsd) throw ParameterError("gsd", "needs {camera} (the optics give the range)");
    if (pitch_range) throw ParameterError("pitch_range", "needs {fov} or {camera}");
    if (yaw != "free") throw ParameterError("yaw", "needs {fov} or {camera}");
    return std::nullopt;
  }
  CameraModel m;
  if (fov) {
    const auto hv = parse_numbers(*fov, 2, "fov");
    m.fov_h_deg = hv[0];
    m.fov_v_deg = hv[1];
    if (gsd) throw ParameterError("gsd", "needs {camera} (the optics give the range)");
  } else {
    const Optics optics = io::read_camera_file(*camera_file);
    m.fov_h_deg = optics.fov_h_deg();
    m.fov_v_deg = optics.fov_v_deg();
    m.name = optics.name.empty() ? *camera_file : optics.name;
    if (gsd) {
      if (!std::isfinite(*gsd) || !(*gsd > 0.0)) {
        throw ParameterError("gsd", "must be a positive number of millimetres per pixel");
      }
      m.gsd_mm_per_px = *gsd;
      sensor.max_range = std::min(sensor.max_range, optics.range_for_gsd(*gsd));
    }
  }
  if (pitch_range) {
    const auto p = parse_numbers(*pitch_range, 2, "pitch_range");
    m.pitch_min_deg = p[0];
    m.pitch_max_deg = p[1];
  }
  m.fixed_yaw_deg = parse_yaw(yaw);
  m.validate();
  sensor.validate();
  return m;
}

std::optional<PlanarSector> CameraFlags::sector() const {
  const char* why = "applies to meshes only (floor plans take --fov H and --yaw)";
  if (camera_file) throw ParameterError("camera", why);
  if (gsd) throw ParameterError("gsd", why);
  if (pitch_range) throw ParameterError("pitch_range", why);
  if (!fov) {
    if (yaw != "free") throw ParameterError("yaw", "needs {fov}");
    return std::nullopt;
  }
  if (fov->find(',') != std::string::npos) {
    throw ParameterError("fov", "floor plans take one angle H (a sector), not H,V");
  }
  PlanarSector s;
  s.fov_deg = parse_numbers(*fov, 1, "fov")[0];
  s.fixed_heading_deg = parse_yaw(yaw);
  s.validate();
  return s;
}

std::string describe(const PlanarSector& sector) {
  char text[128];
  if (sector.fixed_heading_deg) {
    std::snprintf(text, sizeof text, "sector %.4g deg, heading fixed %.4g deg", sector.fov_deg,
                  *sector.fixed_heading_deg);
  } else {
    std::snprintf(text, sizeof text, "sector %.4g deg, heading free", sector.fov_deg);
  }
  return text;
}

std::string describe(const CameraModel& camera, const SensorConstraints& sensor) {
  char text[512];
  std::snprintf(text, sizeof text, "FOV %.4g x %.4g deg, pitch %.4g..%.4g deg, yaw ",
                camera.fov_h_deg, camera.fov_v_deg, camera.pitch_min_deg, camera.pitch_max_deg);
  std::string out = text;
  if (camera.fixed_yaw_deg) {
    std::snprintf(text, sizeof text, "fixed %.4g deg", *camera.fixed_yaw_deg);
    out += text;
  } else {
    out += "free";
  }
  if (camera.gsd_mm_per_px) {
    std::snprintf(text, sizeof text, ", GSD %.4g mm/px: max range %.4g m", *camera.gsd_mm_per_px,
                  sensor.max_range);
    out += text;
  }
  if (!camera.name.empty()) out += " (" + camera.name + ")";
  return out;
}

}  // namespace sightline::app
