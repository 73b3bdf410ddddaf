#include "io/obj_vertex_scan.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/geometry/coordinate_limit.hpp"

namespace sightline::io {

std::optional<std::string> find_bad_obj_vertex(const std::filesystem::path& file, double scale) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::string line;
  std::size_t vertex = 0;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    const auto b = line.find_first_not_of(" \t");
    if (b == std::string::npos || line.compare(b, 2, "v ") != 0) continue;
    ++vertex;
    std::istringstream fields(line.substr(b + 2));
    std::string text[3];
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      fields >> text[k];
      // strtod reads "nan" and "inf" as the importer does; a missing field is not our concern.
      p[k] = std::strtod(text[k].c_str(), nullptr) * scale;
    }
    if (within_coordinate_limit(p)) continue;
    return "line " + std::to_string(number) + ": vertex " + std::to_string(vertex) + " (" +
           text[0] + " " + text[1] + " " + text[2] + ") has " + coordinate_limit_reason(p);
  }
  return std::nullopt;
}

}  // namespace sightline::io
