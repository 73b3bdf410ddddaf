#include "io/mesh_formats.hpp"
#include "io/ascii_lower.hpp"

#include <assimp/Importer.hpp>
#include <assimp/importerdesc.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <sstream>
#include <string_view>

namespace sightline::io {
namespace {

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

const std::vector<std::vector<std::string>>& importer_extension_lists() {
  // Built once: constructing an Importer registers every reader, which is not free.
  static const std::vector<std::vector<std::string>> lists = [] {
    Assimp::Importer importer;
    std::vector<std::vector<std::string>> out;
    for (std::size_t i = 0; i < importer.GetImporterCount(); ++i) {
      const aiImporterDesc* desc = importer.GetImporterInfo(i);
      std::vector<std::string> exts;
      std::istringstream words(desc != nullptr && desc->mFileExtensions != nullptr
                                   ? desc->mFileExtensions
                                   : "");
      for (std::string w; words >> w;) exts.push_back(ascii_lower(w));  // "3mf", "mesh.xml", ...
      out.push_back(std::move(exts));
    }
    return out;
  }();
  return lists;
}

std::vector<std::size_t> importers_claiming(const std::filesystem::path& path) {
  const std::string name = ascii_lower(path.filename().string());
  const auto& lists = importer_extension_lists();
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < lists.size(); ++i) {
    if (std::any_of(lists[i].begin(), lists[i].end(),
                    [&](const std::string& ext) { return ends_with(name, "." + ext); })) {
      out.push_back(i);
    }
  }
  return out;
}

std::vector<std::string> mesh_file_extensions() {
  static const std::vector<std::string> list = [] {
    std::vector<std::string> out{"geojson", "wkt"};
    for (const auto& exts : importer_extension_lists()) out.insert(out.end(), exts.begin(), exts.end());
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }();
  return list;
}

bool is_mesh_file_name(const std::filesystem::path& path) {
  static constexpr std::array<std::string_view, 9> kSkipped = {
      "bvh", "md5anim", "md5camera", "mot", "vta", "pk3", "zip", "xml", "raw"};
  const std::string name = ascii_lower(path.filename().string());
  // "x.mesh.xml" matches both "xml" (skipped) and "mesh.xml" (kept); any kept match wins.
  // A bare ".obj" is a hidden file, not a mesh named "".
  for (const auto& ext : mesh_file_extensions()) {
    if (!ends_with(name, "." + ext) || name.size() == ext.size() + 1) continue;
    if (std::find(kSkipped.begin(), kSkipped.end(), ext) == kSkipped.end()) return true;
  }
  return false;
}

}  // namespace sightline::io
