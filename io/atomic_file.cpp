#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>

#include "core/error.hpp"

namespace sightline::io {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw InputError(path.string(), what + ": " + std::strerror(errno));
}

// Temporary files being written, for remove_pending_temp_files(). A signal handler may only
// read plain memory and call unlink(), so the paths live in fixed buffers guarded by atomic
// states (lock-free on every platform we build for): 0 free, 1 being filled, 2 readable.
struct PendingSlot {
  std::atomic<int> state{0};
  std::array<char, 4096> path{};
};
std::array<PendingSlot, 8> g_pending;

// Registers `tmp`; returns the slot or -1 when all are busy or the path is too long (then an
// interrupt during this write may leave the temporary file behind, nothing worse).
int register_pending(const std::string& tmp) {
  if (tmp.size() >= PendingSlot{}.path.size()) return -1;
  for (std::size_t i = 0; i < g_pending.size(); ++i) {
    int expected = 0;
    if (g_pending[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_pending[i].path.data(), tmp.c_str(), tmp.size() + 1);
      g_pending[i].state.store(2);
      return static_cast<int>(i);
    }
  }
  return -1;
}

void release_pending(int slot) {
  if (slot >= 0) g_pending[static_cast<std::size_t>(slot)].state.store(0);
}

// Writes all of `content` to `fd`, retrying short writes and EINTR; false with errno set.
bool write_all(int fd, std::string_view content) {
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    written += static_cast<std::size_t>(n);
  }
  return true;
}

// Devices and FIFOs: no temporary file, no rename (renaming over /dev/full would replace the
// device node), just the bytes.
void write_in_place(const std::filesystem::path& path, std::string_view content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) fail(path, "cannot open for writing");
  if (!write_all(fd, content)) {
    const int saved = errno;
    ::close(fd);
    errno = saved;
    fail(path, "cannot write");
  }
  if (::close(fd) != 0) fail(path, "cannot close");
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) {
    write_in_place(path, content);
    return;
  }
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::string tmpl = (dir / ("." + path.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) fail(path, "cannot create a temporary file");
  const int slot = register_pending(tmpl);
  // Every failure below removes the temporary file and keeps the errno of the first error.
  auto abandon = [&](const std::string& what, bool close_fd) {
    const int saved = errno;
    if (close_fd) ::close(fd);
    ::unlink(tmpl.c_str());
    release_pending(slot);
    errno = saved;
    fail(path, what);
  };
  if (!write_all(fd, content)) abandon("cannot write", true);
  if (::fsync(fd) != 0 || ::fchmod(fd, 0644) != 0) abandon("cannot flush", true);
  if (::close(fd) != 0) abandon("cannot close", false);
  if (::rename(tmpl.c_str(), path.c_str()) != 0) abandon("cannot rename into place", false);
  release_pending(slot);
}

void remove_pending_temp_files() noexcept {
  for (auto& slot : g_pending) {
    if (slot.state.load() == 2) ::unlink(slot.path.data());
  }
}

}  // namespace sightline::io
