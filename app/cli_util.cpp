#include "app/cli_util.hpp"

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace sightline::app {

std::vector<double> parse_numbers(const std::string& text, std::size_t count,
                                  const std::string& flag) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (used == 0 || used != item.size() || !std::isfinite(v)) {
      throw ParameterError(flag, "'" + item + "' is not a finite number");
    }
    values.push_back(v);
  }
  if (values.size() != count) {
    throw ParameterError(flag, "expected " + std::to_string(count) +
                                   " comma-separated numbers, got '" + text + "'");
  }
  return values;
}

Vec3 parse_vec3(const std::string& text, const std::string& flag) {
  const auto v = parse_numbers(text, 3, flag);
  return {v[0], v[1], v[2]};
}

Aabb parse_box(const std::string& text, const std::string& flag) {
  const auto v = parse_numbers(text, 6, flag);
  Aabb box;
  box.min = {v[0], v[1], v[2]};
  box.max = {v[3], v[4], v[5]};
  if (!(box.min.array() < box.max.array()).all()) {
    throw ParameterError(flag, "needs xmin < xmax, ymin < ymax and zmin < zmax");
  }
  return box;
}

const std::vector<Setting<MeshFlags>>& MeshFlags::settings() {
  using M = MeshFlags;
  static const std::vector<Setting<M>> rows = {
      {.key = "scale",
       .slot = member(&M::scale),
       .help = "Metres per file unit (default: the unit the file states, FBX and COLLADA; else 1)",
       .range = above(0.0),
       .excludes = "units",
       .mesh = Record::WhenSet,
       .floor = Record::WhenSet},
      {.key = "units",
       .slot = member(&M::units),
       .help = "File units: mm, cm, m, in or ft (default: as --scale)"},
      {.key = "up",
       .slot = member(&M::up),
       .help = "The file's up axis: auto (default: from the file; glTF +y, FBX and COLLADA as "
               "they say, IFC +y, others +z), +x, -x, +y, -y, +z or -z. The model is turned so "
               "that it points along +z",
       .mesh = Record::Always},
      {.key = "max_triangles",
       .slot = member(&M::max_triangles),
       .help = "Refuse models with more triangles",
       .range = at_least(1)},
  };
  return rows;
}

io::LoadOptions MeshFlags::load_options() const {
  io::LoadOptions o;
  if (units) o.scale = io::units_to_metres(*units);
  if (scale) o.scale = *scale;
  if (up != "auto") o.up = parse_up_axis(up, "up");
  o.max_triangles = max_triangles;
  return o;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

}  // namespace sightline::app
