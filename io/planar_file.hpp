#pragma once
// Planar input files: format detection and loading into a ready scene.
#include <filesystem>
#include <vector>

#include "core/planar/polygon.hpp"
#include "core/planar/scene.hpp"

namespace sightline::io {

// True for .geojson and .wkt files, and for files of any other extension (.json included)
// whose content sniffs as GeoJSON (a JSON object whose "type" is Polygon, MultiPolygon,
// Feature or FeatureCollection) or as WKT (starts with POLYGON / MULTIPOLYGON). False for
// unreadable files (the caller's own loader then reports them).
bool is_planar_file(const std::filesystem::path& path);

// Reads the polygons of a GeoJSON or WKT file (by extension, else by content).
std::vector<PlanarPolygon> load_planar_polygons(const std::filesystem::path& path);

enum class PlanarMode { Interior, Exterior };

// Loads and validates a workspace; GeometryError from validation becomes InputError(file, ..).
// margin <= 0 picks PlanarWorkspace::default_margin (exterior mode only).
PlanarScene load_planar_scene(const std::filesystem::path& path, PlanarMode mode,
                              double margin = 0.0);

}  // namespace sightline::io
