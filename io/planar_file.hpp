#pragma once
// Planar input files: format detection and loading into a ready scene.
#include <filesystem>
#include <vector>

#include "core/planar/polygon.hpp"
#include "core/planar/scene.hpp"

namespace sightline::io {

// What a planning input is: a floor plan (the planar planner) or a mesh.
enum class InputKind { Mesh, FloorPlan };

// FloorPlan for .geojson and .wkt files; Mesh for a name one of assimp's importers claims
// (io/mesh_formats.hpp), without reading the file; any other name (.json included) is a floor
// plan when its content sniffs as GeoJSON (a JSON object whose "type" is Polygon,
// MultiPolygon, Feature or FeatureCollection; only a file starting with '{' is read whole) or
// as WKT (starts with POLYGON / MULTIPOLYGON), else a mesh. Unreadable files are meshes (the
// mesh loader then reports them).
InputKind input_kind(const std::filesystem::path& path);

// input_kind(path) == InputKind::FloorPlan.
bool is_planar_file(const std::filesystem::path& path);

// Reads the polygons of a GeoJSON or WKT file (by extension, else by content).
std::vector<PlanarPolygon> load_planar_polygons(const std::filesystem::path& path);

enum class PlanarMode { Interior, Exterior };

// Loads and validates a workspace; GeometryError from validation becomes InputError(file, ..).
// margin <= 0 picks PlanarWorkspace::default_margin (exterior mode only).
PlanarScene load_planar_scene(const std::filesystem::path& path, PlanarMode mode,
                              double margin = 0.0);

}  // namespace sightline::io
