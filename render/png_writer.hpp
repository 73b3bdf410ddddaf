#pragma once
// PNG output through libpng. The bytes depend only on the image: no time chunk, no text chunks,
// fixed compression settings. Files are written atomically (temporary file beside the target,
// flushed, then renamed), so a reader never sees half a picture.
#include <filesystem>
#include <string>

#include "render/image.hpp"

namespace sightline::render {

// The PNG encoding of `image` (8-bit RGB). Throws ParameterError("image", ...) when the pixel
// buffer does not match width x height x 3 or a side is not positive, RenderError if libpng fails.
std::string encode_png(const Image& image);

// Encodes and writes `image` to `path`. Throws InputError(path, reason) when the file cannot be
// written; no temporary file is left behind.
void write_png(const std::filesystem::path& path, const Image& image);

}  // namespace sightline::render
