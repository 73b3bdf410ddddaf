#pragma once
// One writer per output folder: an advisory lock (flock) on DIR/.sightline-batch.lock, held for
// the life of the object. The kernel drops it when the process ends in any way (exit, signal,
// kill -9), so a crashed run never leaves the folder locked. Children do not inherit it.
#include <filesystem>
#include <string>

namespace sightline::cli {

class FolderLock {
 public:
  // Takes the lock, or throws InputError(dir, "... is in use by another `sightline batch` (pid
  // N) ...") when another process holds it. `dir` must exist.
  explicit FolderLock(const std::filesystem::path& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  static constexpr const char* kFileName = ".sightline-batch.lock";

 private:
  int fd_ = -1;
};

}  // namespace sightline::cli
