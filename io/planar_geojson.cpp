#include "io/planar_geojson.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"

namespace sightline::io {

namespace {

// GeoJSON in and out with nlohmann's plain json (the ordered json of plan.json is not needed).
using geojson = nlohmann::json;

std::vector<Vec2> ring_of(const geojson& j, const std::string& name) {
  if (!j.is_array()) throw InputError(name, "a ring must be an array of positions");
  std::vector<Vec2> out;
  for (const auto& p : j) {
    if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number())
      throw InputError(name, "a position must be an array of at least two numbers");
    out.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  return out;
}

PlanarPolygon polygon_of(const geojson& rings, const std::string& name) {
  if (!rings.is_array() || rings.empty())
    throw InputError(name, "a Polygon needs at least one ring");
  PlanarPolygon poly;
  poly.outer = ring_of(rings[0], name);
  for (std::size_t i = 1; i < rings.size(); ++i) poly.holes.push_back(ring_of(rings[i], name));
  return poly;
}

void collect(const geojson& j, const std::string& name, std::vector<PlanarPolygon>& out) {
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string())
    throw InputError(name, "expected a GeoJSON object with a \"type\"");
  const std::string type = j["type"];
  if (type == "FeatureCollection") {
    if (!j.contains("features") || !j["features"].is_array())
      throw InputError(name, "FeatureCollection without a \"features\" array");
    for (const auto& f : j["features"]) collect(f, name, out);
  } else if (type == "Feature") {
    if (!j.contains("geometry") || j["geometry"].is_null())
      throw InputError(name, "Feature without a geometry");
    collect(j["geometry"], name, out);
  } else if (type == "Polygon") {
    if (!j.contains("coordinates")) throw InputError(name, "Polygon without coordinates");
    out.push_back(polygon_of(j["coordinates"], name));
  } else if (type == "MultiPolygon") {
    if (!j.contains("coordinates") || !j["coordinates"].is_array())
      throw InputError(name, "MultiPolygon without a coordinates array");
    for (const auto& rings : j["coordinates"]) out.push_back(polygon_of(rings, name));
  } else {
    throw InputError(name, "unsupported GeoJSON type \"" + type +
                               "\" (expected Polygon, MultiPolygon, Feature or FeatureCollection)");
  }
}

}  // namespace

std::vector<PlanarPolygon> parse_planar_geojson(std::string_view text, const std::string& name) {
  geojson j;
  try {
    j = geojson::parse(text.begin(), text.end());
  } catch (const geojson::exception& e) {
    throw InputError(name, std::string("invalid JSON: ") + e.what());
  }
  std::vector<PlanarPolygon> out;
  collect(j, name, out);
  if (out.empty()) throw InputError(name, "no polygon found");
  return out;
}

std::vector<PlanarPolygon> read_planar_geojson(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return parse_planar_geojson(s.str(), path.string());
}

std::string planar_geojson(std::span<const PlanarPolygon> polygons, const std::string& properties) {
  auto ring = [](const std::vector<Vec2>& pts) {
    geojson r = geojson::array();
    for (const auto& p : pts) r.push_back({p.x(), p.y()});
    if (!pts.empty()) r.push_back({pts.front().x(), pts.front().y()});
    return r;
  };
  geojson coords = geojson::array();
  for (const auto& poly : polygons) {
    geojson rings = geojson::array();
    rings.push_back(ring(poly.outer));
    for (const auto& h : poly.holes) rings.push_back(ring(h));
    coords.push_back(rings);
  }
  geojson feature = {{"type", "Feature"},
                     {"properties", geojson::parse(properties)},
                     {"geometry", {{"type", "MultiPolygon"}, {"coordinates", coords}}}};
  geojson fc = {{"type", "FeatureCollection"}, {"features", geojson::array({feature})}};
  return fc.dump() + "\n";
}

}  // namespace sightline::io
