#pragma once
// Atomic file output: content goes to a temporary file beside the target, is flushed and
// fsync'ed, then renamed over the target, so readers (and a killed run) never see a partial file.
#include <filesystem>
#include <string_view>

namespace sightline::io {

// Writes `content` to `path` atomically. Throws InputError (file, reason) on any failure,
// e.g. a full disk ("No space left on device"), leaving no temporary file behind.
// A target that exists and is not a regular file (a device or FIFO, or a symlink to one such
// as /dev/stdout) cannot be replaced by a rename; it is written in place instead.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// Unlinks the temporary files of writes still in progress. Async-signal-safe: meant for a
// SIGINT/SIGTERM handler, so an interrupted run leaves no `.NAME.tmp-XXXXXX` behind.
void remove_pending_temp_files() noexcept;

}  // namespace sightline::io
