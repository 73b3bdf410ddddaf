#include "io/camera_file.hpp"

#include <cmath>
#include <utility>

#include "core/error.hpp"
#include "io/toml_file.hpp"

namespace sightline::io {

Optics read_camera_file(const std::filesystem::path& file) {
  const toml::table table = read_toml_file(file, "camera file");
  Optics o;
  struct Key {
    const char* name;
    double* value;
    bool integer;  // pixel counts
  };
  const Key keys[] = {{"sensor_width_mm", &o.sensor_width_mm, false},
                      {"sensor_height_mm", &o.sensor_height_mm, false},
                      {"focal_length_mm", &o.focal_length_mm, false},
                      {"image_width_px", &o.image_width_px, true},
                      {"image_height_px", &o.image_height_px, true}};
  // A misspelt key would otherwise be ignored and its value missed (or defaulted).
  std::vector<std::string> known = {"name"};
  for (const auto& k : keys) known.push_back(k.name);
  for (const auto& [key, node] : table) check_toml_key(file, std::string(key.str()), node, known);
  if (const auto* n = table.get("name"); n && !n->is_string()) {
    throw InputError(file.string(), "line " + std::to_string(n->source().begin.line) +
                                        ": key name must be a string");
  }
  o.name = table["name"].value_or(std::string());
  for (const auto& k : keys) {
    const toml::node* n = table.get(k.name);
    const auto v = n ? n->value<double>() : std::nullopt;  // integers convert too
    if (!v) throw InputError(file.string(), std::string("missing or non-numeric key ") + k.name);
    const std::string line = "line " + std::to_string(n->source().begin.line) + ": ";
    if (!std::isfinite(*v) || !(*v > 0.0)) {
      throw InputError(file.string(), line + "key " + k.name + " must be a positive number");
    }
    if (k.integer && std::floor(*v) != *v) {
      throw InputError(file.string(), line + "key " + k.name + " must be an integer (pixels)");
    }
    *k.value = *v;
  }
  return o;
}

}  // namespace sightline::io
