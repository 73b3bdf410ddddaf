#include "io/camera_file.hpp"

#include <cmath>
#include <utility>

#include "core/error.hpp"
#include "io/toml_file.hpp"

namespace sightline::io {

Optics read_camera_file(const std::filesystem::path& file) {
  const toml::table table = read_toml_file(file, "camera file");
  Optics o;
  o.name = table["name"].value_or(std::string());
  const std::pair<const char*, double*> keys[] = {{"sensor_width_mm", &o.sensor_width_mm},
                                                  {"sensor_height_mm", &o.sensor_height_mm},
                                                  {"focal_length_mm", &o.focal_length_mm},
                                                  {"image_width_px", &o.image_width_px},
                                                  {"image_height_px", &o.image_height_px}};
  for (const auto& [key, value] : keys) {
    const auto v = table[key].value<double>();  // integers convert too
    if (!v) throw InputError(file.string(), std::string("missing or non-numeric key ") + key);
    if (!std::isfinite(*v) || !(*v > 0.0)) {
      throw InputError(file.string(), std::string("key ") + key + " must be a positive number");
    }
    *value = *v;
  }
  return o;
}

}  // namespace sightline::io
