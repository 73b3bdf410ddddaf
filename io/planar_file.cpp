#include "io/planar_file.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "io/planar_geojson.hpp"
#include "io/planar_wkt.hpp"

namespace sightline::io {

namespace {

std::string lower_ext(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

enum class Sniff { None, GeoJson, Wkt };

// Content sniffing: JSON must parse as a whole to count; WKT is recognised by its first word.
Sniff sniff(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Sniff::None;
  std::ostringstream all;
  all << in.rdbuf();
  const std::string head = all.str();
  std::size_t i = 0;
  while (i < head.size() && std::isspace(static_cast<unsigned char>(head[i]))) ++i;
  if (i >= head.size()) return Sniff::None;
  if (head[i] == '{') {
    try {
      const auto j = nlohmann::json::parse(head, nullptr, false);
      if (j.is_object() && j.contains("type") && j["type"].is_string()) {
        const std::string t = j["type"];
        if (t == "Polygon" || t == "MultiPolygon" || t == "Feature" || t == "FeatureCollection")
          return Sniff::GeoJson;
      }
    } catch (const nlohmann::json::exception&) {
    }
    return Sniff::None;
  }
  std::string word;
  for (std::size_t k = i; k < head.size() && std::isalpha(static_cast<unsigned char>(head[k])); ++k)
    word += static_cast<char>(std::toupper(static_cast<unsigned char>(head[k])));
  if (word == "POLYGON" || word == "MULTIPOLYGON") return Sniff::Wkt;
  return Sniff::None;
}

}  // namespace

bool is_planar_file(const std::filesystem::path& path) {
  const std::string e = lower_ext(path);
  if (e == ".geojson" || e == ".wkt") return true;
  return sniff(path) != Sniff::None;
}

std::vector<PlanarPolygon> load_planar_polygons(const std::filesystem::path& path) {
  const std::string e = lower_ext(path);
  if (e == ".geojson") return read_planar_geojson(path);
  if (e == ".wkt") return read_planar_wkt(path);
  if (!std::filesystem::exists(path)) throw InputError(path.string(), "no such file");
  switch (sniff(path)) {
    case Sniff::GeoJson: return read_planar_geojson(path);
    case Sniff::Wkt: return read_planar_wkt(path);
    case Sniff::None: break;
  }
  throw InputError(path.string(), "not a GeoJSON or WKT floor plan");
}

PlanarScene load_planar_scene(const std::filesystem::path& path, PlanarMode mode, double margin) {
  const auto polys = load_planar_polygons(path);
  try {
    if (mode == PlanarMode::Exterior) {
      const double m = margin > 0.0 ? margin : PlanarWorkspace::default_margin(polys);
      return PlanarScene(PlanarWorkspace::exterior(polys, m));
    }
    return PlanarScene(PlanarWorkspace::interior(polys));
  } catch (const GeometryError& e) {
    throw InputError(path.string(), e.what());
  }
}

}  // namespace sightline::io
