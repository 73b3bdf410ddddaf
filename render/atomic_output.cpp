#include "render/atomic_output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "core/error.hpp"

namespace sightline::render {

void write_atomically(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::string tmp = (dir / ("." + path.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) {
    throw InputError(path.string(), std::string("cannot create a temporary file: ") +
                                        std::strerror(errno));
  }
  const char* failed = nullptr;
  std::size_t done = 0;
  while (!failed && done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno != EINTR) failed = "cannot write";
    if (n > 0) done += static_cast<std::size_t>(n);
  }
  if (!failed && (::fsync(fd) != 0 || ::fchmod(fd, 0644) != 0)) failed = "cannot flush";
  int err = errno;
  if (::close(fd) != 0 && !failed) {
    failed = "cannot close";
    err = errno;
  }
  if (!failed && ::rename(tmp.c_str(), path.c_str()) != 0) {
    failed = "cannot rename into place";
    err = errno;
  }
  if (failed) {
    ::unlink(tmp.c_str());
    throw InputError(path.string(), std::string(failed) + ": " + std::strerror(err));
  }
}

}  // namespace sightline::render
