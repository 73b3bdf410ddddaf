#pragma once
// Atomic file output: content goes to a temporary file beside the target, is flushed and
// fsync'ed, then renamed over the target, so readers (and a killed run) never see a partial file.
#include <filesystem>
#include <string_view>

namespace sightline::io {

// Writes `content` to `path` atomically. Throws InputError (file, reason) on any failure,
// e.g. a full disk, leaving no temporary file behind.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace sightline::io
