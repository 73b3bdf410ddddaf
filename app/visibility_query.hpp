#pragma once
// What one viewpoint sees: the `sightline visibility` flags, their checks and the computation,
// shared by the command (tools/cmd_visibility.cpp) and the Python module's visibility().
#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/camera_flags.hpp"
#include "app/cli_util.hpp"
#include "app/sensor_flags.hpp"
#include "core/camera/camera_model.hpp"
#include "core/camera/frame.hpp"
#include "core/geometry/mesh.hpp"
#include "core/geometry/patches.hpp"
#include "core/geometry/sensor.hpp"

namespace sightline::app {

struct VisibilityFlags {
  std::string from;  // "X,Y,Z"
  MeshFlags mesh_flags;
  SensorFlags sensor;
  CameraFlags camera;
  std::optional<std::string> look_at;
  std::optional<double> yaw, pitch;

  // --from, the sensor, camera and mesh flags, --look-at, --yaw, --pitch.
  void add_to(CLI::App& sub);
};

// The checked request: ParameterError naming the setting otherwise (before any mesh is loaded).
struct VisibilityRequest {
  Vec3 from = Vec3::Zero();
  SensorConstraints sensor;
  std::optional<CameraModel> camera;
  std::optional<Pose> pose;  // with a camera: where it looks
  std::optional<double> patch_size;
};
VisibilityRequest visibility_request(const VisibilityFlags& flags);

struct VisibilityReport {
  PatchSet patches;
  std::vector<std::uint32_t> seen;  // ids of the patches seen (ascending)
  double seen_area = 0.0;           // m^2
  double fraction = 0.0;            // of the surface area
  std::size_t rays = 0;
  std::vector<std::string> warnings;  // e.g. the default patch size grown to fit the budget
};
VisibilityReport visibility_of(const Mesh& mesh, const VisibilityRequest& request);

}  // namespace sightline::app
