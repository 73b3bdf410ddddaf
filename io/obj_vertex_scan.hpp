#pragma once
// Names a bad vertex of an OBJ file by the file's own numbering. The importer renumbers vertices
// (one per face corner), so the mesh builder's index means nothing to the user; when it refuses
// a vertex, the loader scans the `v` lines for the first one with a NaN, an infinity or a
// coordinate beyond the coordinate limit (after `scale`).
#include <filesystem>
#include <optional>
#include <string>

namespace sightline::io {

// "line L: vertex N (x y z) has <reason>", N counted from 1 as OBJ faces count them; nullopt
// when no `v` line is bad or the file cannot be read.
std::optional<std::string> find_bad_obj_vertex(const std::filesystem::path& file, double scale);

}  // namespace sightline::io
