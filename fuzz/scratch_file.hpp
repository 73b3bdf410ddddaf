#pragma once
// A fuzz input as a real file: the readers take paths, so each input is written to a scratch
// file (named with the extension the reader expects) and removed when the input is done.
//
// One scratch file per input, removed as soon as the input is read: with -fork=1 every job is
// a new process, so a file kept per process was left behind by each. A process that dies
// inside a read (a finding) cannot remove its file: scripts/fuzz.sh points TMPDIR at a folder
// of its own and removes it.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace sightline::fuzz {

class ScratchFile {
 public:
  // `extension` with its dot (".obj"), or empty.
  ScratchFile(const std::uint8_t* data, std::size_t size, const std::string& extension) {
    std::string tmpl =
        (std::filesystem::temp_directory_path() / ("sightline-fuzz-XXXXXX" + extension)).string();
    const int fd = ::mkstemps(tmpl.data(), static_cast<int>(extension.size()));
    if (fd < 0) std::abort();  // cannot fuzz at all without a scratch file
    path_ = tmpl;
    for (std::size_t done = 0; done < size;) {
      const ssize_t n = ::write(fd, data + done, size - done);
      if (n <= 0) std::abort();
      done += static_cast<std::size_t>(n);
    }
    ::close(fd);
  }
  ~ScratchFile() { ::unlink(path_.c_str()); }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace sightline::fuzz
