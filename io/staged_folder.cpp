#include "io/staged_folder.hpp"

#include <stdlib.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace sightline::io {
namespace fs = std::filesystem;

StagedFolder::StagedFolder(fs::path target) : target_(std::move(target)) {
  target_ = target_.lexically_normal();
  if (target_.has_filename() == false) target_ = target_.parent_path();  // "out/" -> "out"
  const fs::path parent = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw InputError(target_.string(), "cannot create the output folder: " + ec.message());
  std::string tmpl = (parent / ("." + target_.filename().string() + ".staging-XXXXXX")).string();
  if (::mkdtemp(tmpl.data()) == nullptr) {
    throw InputError(target_.string(),
                     "cannot create a staging folder beside it: " +
                         std::error_code(errno, std::generic_category()).message());
  }
  dir_ = tmpl;
}

StagedFolder::~StagedFolder() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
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
