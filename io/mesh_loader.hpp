#pragma once
// Reading meshes from files. Every format assimp understands (OBJ, STL, PLY, OFF, glTF/GLB, FBX,
// Collada, 3DS, ...) is accepted; the node hierarchy is flattened here so that each node instance
// of a mesh becomes its own object with its world transform applied.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry/mesh.hpp"
#include "io/face_account.hpp"

namespace sightline::io {

struct LoadOptions {
  // Multiplies every coordinate after node transforms: file units -> metres. Finite, > 0.
  double scale = 1.0;
  // Models with more triangles (counted over all node instances) are refused, before the big
  // vertex and triangle arrays are built.
  std::size_t max_triangles = 50'000'000;
};

// Metres per unit for "mm", "cm", "m", "in" or "ft" (exact, lower case).
// Throws ParameterError("--units", ...) for anything else.
double units_to_metres(std::string_view unit);

struct LoadedMesh {
  Mesh mesh;
  std::size_t points_lines_dropped = 0;  // point and line primitives ignored (per instance)
  double load_ms = 0.0;                  // wall time of import + flattening + build_mesh
  std::vector<std::string> warnings;     // human-readable, for stderr; never fatal
  // Declared against loaded counts (io/face_account.hpp); its face_loss_warnings() are also
  // in `warnings`.
  FaceAccount faces;
};

// Loads `path`, applies options.scale and validates the result with build_mesh().
// Throws ParameterError("--scale", ...) for a non-finite or non-positive scale, and
// InputError(file, reason) when the file is missing, a directory, unreadable, empty, in an
// unrecognised or malformed format, has no triangles, NaN/Inf coordinates, only degenerate
// triangles, or more than options.max_triangles triangles. PLY triangle strips, which assimp
// drops, are read by io/ply_strips.hpp instead (its errors name the element and row).
// Thread-safe, but loads are serialised: assimp's logger is process-global.
LoadedMesh load_mesh(const std::filesystem::path& path, const LoadOptions& options = {});

}  // namespace sightline::io
