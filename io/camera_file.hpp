#pragma once
// Camera files (TOML): a camera's optics as its datasheet gives them.
//   name = "DJI Phantom 4 Pro (FC6310)"      # optional
//   sensor_width_mm = 13.2
//   sensor_height_mm = 8.8
//   focal_length_mm = 8.8
//   image_width_px = 5472
//   image_height_px = 3648
#include <filesystem>

#include "core/camera/optics.hpp"

namespace sightline::io {

// Throws InputError(file, reason) for a missing file, a syntax error, an unknown key ("line L:
// unknown key 'K' (did you mean 'k'?)"), a missing, non-numeric or non-positive key, or pixel
// counts that are not integers (the reason names the key and its line).
Optics read_camera_file(const std::filesystem::path& file);

}  // namespace sightline::io
