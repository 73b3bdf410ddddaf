#pragma once
// GeoJSON floor plans: Polygon, MultiPolygon, Feature (with one of those) or FeatureCollection
// (every feature's polygons, in order). Coordinates are taken as planar metres (x, y); a third
// coordinate is ignored; no CRS reprojection is done. Errors: InputError(file, reason).
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/planar/polygon.hpp"

namespace sightline::io {

// Parses GeoJSON text; `name` is the file name used in errors.
std::vector<PlanarPolygon> parse_planar_geojson(std::string_view text, const std::string& name);
std::vector<PlanarPolygon> read_planar_geojson(const std::filesystem::path& path);

// A FeatureCollection with one MultiPolygon feature (rings closed, as RFC 7946 asks), with
// `properties` (a JSON object text, "{}" by default) on the feature.
std::string planar_geojson(std::span<const PlanarPolygon> polygons,
                           const std::string& properties = "{}");

}  // namespace sightline::io
