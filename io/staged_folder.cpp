#include "io/staged_folder.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>

#include <fstream>
#include <regex>
#include <sstream>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace sightline::io {
namespace fs = std::filesystem;

namespace {

std::string errno_text() {
  return std::error_code(errno, std::generic_category()).message();
}

// Opens a folder for flock (O_CLOEXEC: a child process the run starts does not inherit it).
// A staging folder is opened without following a link (a link is never ours to remove); the
// target may be a link to a folder.
int open_folder(const fs::path& dir, bool follow_link = false) {
  return ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC | (follow_link ? 0 : O_NOFOLLOW));
}

// Removes every `prefix*` folder in `parent` that nobody holds a lock on; returns them.
std::vector<fs::path> remove_unlocked_staging(const fs::path& parent, const std::string& prefix) {
  std::vector<fs::path> removed;
  std::error_code ec;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    std::error_code e2;
    if (n.rfind(prefix, 0) != 0 || it->is_symlink(e2) || !it->is_directory(e2)) continue;
    const int fd = open_folder(it->path());
    if (fd < 0) continue;
    // Locked: its run is alive. Unlocked: its run is gone (or not yet locked it; a writer
    // re-checks its folder after locking, see the constructor). Removed while we hold the lock.
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      fs::remove_all(it->path(), e2);
      if (!e2) removed.push_back(it->path());
    }
    ::close(fd);
  }
  return removed;
}

}  // namespace

StagedFolder::StagedFolder(fs::path target) : target_(std::move(target)) {
  target_ = target_.lexically_normal();
  if (target_.has_filename() == false) target_ = target_.parent_path();  // "out/" -> "out"
  const fs::path parent = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw InputError(target_.string(), "cannot create the output folder: " + ec.message());
  const std::string prefix = "." + target_.filename().string() + ".staging-";
  removed_ = remove_unlocked_staging(parent, prefix);
  // Between mkdtemp and flock another run's cleanup may take the new folder for a dead run's
  // and remove it: then the lock (taken after that cleanup lets go) is on a removed folder
  // (no links left), and a new one is made.
  for (int attempt = 0; attempt < 8 && lock_fd_ < 0; ++attempt) {
    std::string tmpl = (parent / (prefix + "XXXXXX")).string();
    if (::mkdtemp(tmpl.data()) == nullptr) {
      throw InputError(target_.string(),
                       "cannot create a staging folder beside it: " + errno_text());
    }
    const int fd = open_folder(tmpl);
    if (fd < 0 || ::flock(fd, LOCK_EX) != 0) {
      const std::string why = errno_text();
      if (fd >= 0) ::close(fd);
      fs::remove_all(tmpl, ec);
      throw InputError(target_.string(), "cannot lock the staging folder beside it: " + why);
    }
    struct stat st {};
    if (::fstat(fd, &st) == 0 && st.st_nlink > 0) {
      dir_ = tmpl;
      lock_fd_ = fd;
    } else {
      ::close(fd);
    }
  }
  if (lock_fd_ < 0) {
    throw InputError(target_.string(),
                     "cannot keep a staging folder beside it (removed by other runs each time)");
  }
}

StagedFolder::~StagedFolder() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
  ::close(lock_fd_);  // after the removal, so no other run sees the folder half removed
}

std::vector<fs::path> StagedFolder::commit(const std::function<bool(const std::string&)>& stale,
                                           const std::string& last) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    names.push_back(it->path().filename().string());
  }
  if (ec) throw InputError(dir_.string(), "cannot list the staged files: " + ec.message());
  fs::create_directories(target_, ec);
  if (ec || !fs::is_directory(target_)) {
    throw InputError(target_.string(),
                     "cannot create the output folder" +
                         (ec ? ": " + ec.message() : std::string(": not a folder")));
  }
  // One commit at a time per target: two runs writing into the same folder at once each
  // move a whole set in, one after the other, so the folder ends with the later run's files
  // only (its commit removes the earlier one's as stale), never a mix.
  const int target_fd = open_folder(target_, true);
  if (target_fd < 0 || ::flock(target_fd, LOCK_EX) != 0) {
    const std::string why = errno_text();
    if (target_fd >= 0) ::close(target_fd);
    throw InputError(target_.string(), "cannot lock the output folder: " + why);
  }
  struct Unlock {
    int fd;
    ~Unlock() { ::close(fd); }
  } unlock{target_fd};
  // Nothing in the target changes until every name is known to be replaceable.
  std::vector<std::string> in_place;
  for (const auto& n : names) {
    const fs::path t = target_ / n;
    const auto st = fs::status(t, ec);
    if (!fs::exists(st)) continue;
    if (fs::is_directory(st)) {
      throw InputError(t.string(),
                       "is a folder, so the file cannot be written there (the output "
                       "folder was left as it was)");
    }
    if (!fs::is_regular_file(st)) in_place.push_back(n);
  }
  for (const auto& n : in_place) {  // devices cannot be renamed over: written through
    std::ifstream in(dir_ / n, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    write_file_atomically(target_ / n, text.str());
  }
  if (!last.empty()) fs::remove(target_ / last, ec);  // the folder is incomplete from here on
  const auto move_in = [&](const std::string& n) {
    fs::rename(dir_ / n, target_ / n, ec);
    if (ec) throw InputError((target_ / n).string(), "cannot be written: " + ec.message());
  };
  for (const auto& n : names) {
    if (n == last || std::find(in_place.begin(), in_place.end(), n) != in_place.end()) continue;
    move_in(n);
  }
  std::vector<fs::path> removed;
  for (fs::directory_iterator it(target_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (!stale(n) || std::find(names.begin(), names.end(), n) != names.end()) continue;
    std::error_code e2;
    if (!it->is_regular_file(e2) || it->is_symlink(e2)) continue;
    removed.push_back(it->path());
  }
  for (const auto& p : removed) fs::remove(p, ec);
  if (!last.empty() && std::find(names.begin(), names.end(), last) != names.end()) move_in(last);
  committed_ = true;
  return removed;
}

bool is_mission_file(const std::string& name) {
  static const std::regex ours(
      R"(mission(_[0-9]+)?\.(plan|waypoints|kml|csv)|sorties\.(json|html))");
  return std::regex_match(name, ours);
}

bool is_plan_folder_file(const std::string& name) {
  static const std::regex ours(
      R"(plan\.json|guards\.csv|path\.(csv|ply|gltf)|config\.toml|report\.html|view_[A-Za-z0-9_]+\.png)");
  return std::regex_match(name, ours) || is_mission_file(name);
}

}  // namespace sightline::io
