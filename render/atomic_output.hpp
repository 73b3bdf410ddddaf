#pragma once
// Atomic file output for the renderer's files (PNG, HTML): content goes to a temporary file
// beside the target, is fsync'ed, then renamed over it, so a reader or a killed run never sees a
// partial file. Kept here because render/ links only core (io has its own equivalent).
#include <filesystem>
#include <string_view>

namespace sightline::render {

// Throws InputError(path, reason) on any failure, leaving no temporary file behind.
void write_atomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace sightline::render
