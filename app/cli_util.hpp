#pragma once
// Small helpers shared by the sub-commands: parsing "X,Y,Z" style values, the mesh-loading
// flags every command takes, and machine facts for benchmark output.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/setting.hpp"
#include "core/math.hpp"
#include "io/mesh_loader.hpp"

namespace sightline::app {

// Parses `count` comma-separated finite numbers; throws ParameterError(flag) otherwise.
std::vector<double> parse_numbers(const std::string& text, std::size_t count,
                                  const std::string& flag);
Vec3 parse_vec3(const std::string& text, const std::string& flag);
// "xmin,ymin,zmin,xmax,ymax,zmax"
Aabb parse_box(const std::string& text, const std::string& flag);

// --scale / --units / --up / --max-triangles, added to a sub-command.
struct MeshFlags {
  std::optional<double> scale;
  std::optional<std::string> units;
  std::string up = "auto";
  std::size_t max_triangles = io::LoadOptions{}.max_triangles;
  // scale, units, up, max_triangles (rows in cli_util.cpp).
  static const std::vector<Setting<MeshFlags>>& settings();
  void add_to(CLI::App& sub) { add_settings(sub, settings(), *this); }
  io::LoadOptions load_options() const;
};

// "CPU model name" from /proc/cpuinfo, or "unknown".
std::string cpu_model();

// Whether stderr is a terminal (progress output is only shown then).
bool stderr_is_terminal();

}  // namespace sightline::app
