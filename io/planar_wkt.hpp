#pragma once
// WKT floor plans: one or more POLYGON / MULTIPOLYGON geometries (case-insensitive, separated
// by whitespace or ';'); coordinates are planar metres "x y" (extra ordinates after a Z or M
// tag are ignored). EMPTY geometries contribute nothing. Errors: InputError(file, reason).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/planar/polygon.hpp"

namespace sightline::io {

std::vector<PlanarPolygon> parse_planar_wkt(std::string_view text, const std::string& name);
std::vector<PlanarPolygon> read_planar_wkt(const std::filesystem::path& path);

}  // namespace sightline::io
