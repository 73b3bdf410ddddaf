#include "io/planar_file.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "io/mesh_formats.hpp"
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

// Content sniffing: JSON must parse as a whole to count (only a file whose first non-space
// character is '{' is read whole); WKT is recognised by its first word.
Sniff sniff(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Sniff::None;
  in >> std::ws;
  const int first = in.peek();
  if (first == std::char_traits<char>::eof()) return Sniff::None;
  if (first == '{') {
    std::ostringstream all;
    all << in.rdbuf();
    const auto j = nlohmann::json::parse(all.str(), nullptr, false);
    if (j.is_object() && j.contains("type") && j["type"].is_string()) {
      const std::string t = j["type"];
      if (t == "Polygon" || t == "MultiPolygon" || t == "Feature" || t == "FeatureCollection")
        return Sniff::GeoJson;
    }
    return Sniff::None;
  }
  std::string word;
  for (int c = in.get(); c != std::char_traits<char>::eof() && std::isalpha(c) &&
                         word.size() < sizeof("MULTIPOLYGON");
       c = in.get()) {
    word += static_cast<char>(std::toupper(c));
  }
  if (word == "POLYGON" || word == "MULTIPOLYGON") return Sniff::Wkt;
  return Sniff::None;
}

}  // namespace

InputKind input_kind(const std::filesystem::path& path) {
  const std::string e = lower_ext(path);
  if (e == ".geojson" || e == ".wkt") return InputKind::FloorPlan;
  if (!importers_claiming(path).empty()) return InputKind::Mesh;
  return sniff(path) != Sniff::None ? InputKind::FloorPlan : InputKind::Mesh;
}

bool is_planar_file(const std::filesystem::path& path) {
  return input_kind(path) == InputKind::FloorPlan;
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
