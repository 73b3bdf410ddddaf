#include "io/mesh_formats.hpp"

#include <assimp/Importer.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <string_view>

namespace sightline::io {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

std::vector<std::string> mesh_file_extensions() {
  // Built once: constructing an Importer registers every reader, which is not free.
  static const std::vector<std::string> list = [] {
    Assimp::Importer importer;
    std::string joined;  // "*.3ds;*.obj;..."
    importer.GetExtensionList(joined);
    std::vector<std::string> out{"geojson", "wkt"};
    std::size_t start = 0;
    while (start <= joined.size()) {
      std::size_t end = joined.find(';', start);
      if (end == std::string::npos) end = joined.size();
      std::string item = joined.substr(start, end - start);
      if (item.rfind("*.", 0) == 0) item = item.substr(2);
      if (!item.empty()) out.push_back(lower(item));
      start = end + 1;
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }();
  return list;
}

bool is_mesh_file_name(const std::filesystem::path& path) {
  static constexpr std::array<std::string_view, 9> kSkipped = {
      "bvh", "md5anim", "md5camera", "mot", "vta", "pk3", "zip", "xml", "raw"};
  const std::string name = lower(path.filename().string());
  // "x.mesh.xml" matches both "xml" (skipped) and "mesh.xml" (kept); any kept match wins.
  // A bare ".obj" is a hidden file, not a mesh named "".
  for (const auto& ext : mesh_file_extensions()) {
    if (!ends_with(name, "." + ext) || name.size() == ext.size() + 1) continue;
    if (std::find(kSkipped.begin(), kSkipped.end(), ext) == kSkipped.end()) return true;
  }
  return false;
}

}  // namespace sightline::io
