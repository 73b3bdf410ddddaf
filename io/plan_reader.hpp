#pragma once
// Reading a plan.json back (schema "sightline.plan/1", as io/plan_json.cpp writes it): the
// fields `sightline render` needs to draw a plan again without planning, plus the whole
// document for the report.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/camera/camera_model.hpp"
#include "core/camera/frame.hpp"
#include "core/geometry/sensor.hpp"
#include "core/geometry/up_axis.hpp"
#include "core/math.hpp"
#include "io/mesh_loader.hpp"

namespace sightline::io {

struct StoredPlan {
  nlohmann::ordered_json json;  // the whole document
  std::string mesh;             // input.mesh, as the planning run was given it
  double scale = 1.0;           // input.scale
  UpAxis up;                    // input.up (+z for plans written before it was recorded)
  std::size_t triangles = 0;    // input.triangles (to check the reloaded mesh)
  SensorConstraints sensor;     // constraints (max_range null = unlimited)
  std::optional<double> clearance;  // constraints.clearance (absent in older plans)
  // constraints.views_per_point and triangulation_angle_deg [lo, hi]: multi-view plans only.
  std::optional<std::size_t> views_per_point;
  std::pair<double, double> triangulation_angle_deg{0.0, 0.0};
  double patch_size = 0.0;      // patches.size
  std::size_t patch_count = 0;  // patches.count (to check the rebuilt patches)
  std::vector<Vec3> guards;     // reachable guards, in guard id order
  std::vector<Vec3> unreachable_guards;
  // With a camera (constraints.fov_h_deg present): its model and every guard's orientation.
  std::optional<CameraModel> camera;
  std::vector<Orientation> views, unreachable_views;
  std::vector<std::pair<std::size_t, std::size_t>> unreachable_patch_runs;  // [first, count]
  std::vector<std::size_t> tour;
  std::vector<Vec3> path;
  Vec3 start = Vec3::Zero();
  bool closed = false;
  double path_length = 0.0;
};

// Throws InputError(path, reason) when the file is missing, not JSON, of another schema, or a
// field is missing or of the wrong type (the reason names the field).
StoredPlan read_plan(const std::filesystem::path& path);

// How to load the plan's mesh again into the same plan frame: its scale and up axis as given.
LoadOptions load_options(const StoredPlan& plan);

}  // namespace sightline::io
