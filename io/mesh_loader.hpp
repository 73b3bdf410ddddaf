#pragma once
// Reading meshes from files. Every format assimp understands (OBJ, STL, PLY, OFF, glTF/GLB, FBX,
// Collada, 3DS, ...) is accepted; the node hierarchy is flattened here so that each node instance
// of a mesh becomes its own object with its world transform applied. The result is in the plan
// frame (right-handed, z up, metres): the file's coordinates are scaled to metres, then turned
// by a proper rotation that takes the file's up axis to +z.
//
// The file's up axis when not given (README, "Up axis and units"):
//   metadata UpAxis/UpAxisSign (FBX) ...... as the file says
//   glTF / GLB ............................ +y (their specification)
//   COLLADA ............................... its <up_axis> (default Y_UP)
//   IFC ................................... +y (as assimp delivers it)
//   anything else (STL, PLY, OBJ, OFF, 3MF) +z
// Units when not given: FBX UnitScaleFactor (centimetres per unit), COLLADA <unit meter>,
// otherwise 1 unit = 1 m (glTF is metres by its specification).
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry/mesh.hpp"
#include "core/geometry/up_axis.hpp"
#include "io/face_account.hpp"

namespace sightline::io {

struct LoadOptions {
  // Metres per file unit, multiplied into every coordinate after node transforms. Finite, > 0.
  // nullopt: the file's own unit where it states one, else 1.
  std::optional<double> scale;
  // The file's up axis; nullopt: detected from the file (the rules above).
  std::optional<UpAxis> up;
  // Models with more triangles (counted over all node instances) are refused, before the big
  // vertex and triangle arrays are built.
  std::size_t max_triangles = 50'000'000;
};

// Metres per unit for "mm", "cm", "m", "in" or "ft" (exact, lower case).
// Throws ParameterError("units", ...) for anything else.
double units_to_metres(std::string_view unit);

struct LoadedMesh {
  Mesh mesh;                 // in the plan frame
  double scale = 1.0;        // metres per file unit used
  std::string scale_source;  // "given", "FBX UnitScaleFactor", "COLLADA <unit>" or "default"
  UpAxis up;                 // the file's up axis, as detected or given
  std::string up_source;     // "given", "FBX UpAxis", "glTF", "COLLADA <up_axis>", "IFC", "default"
  // Applied to the file's coordinates after `scale` (the file's coordinates: node transforms
  // applied; for IFC, as assimp delivers them, +y up): plan = to_plan_frame * scale * file.
  Mat3 to_plan_frame = Mat3::Identity();
  std::size_t points_lines_dropped = 0;  // point and line primitives ignored (per instance)
  double load_ms = 0.0;                  // wall time of import + flattening + build_mesh
  std::vector<std::string> warnings;     // human-readable, for stderr; never fatal
  // Declared against loaded counts (io/face_account.hpp); its face_loss_warnings() are also
  // in `warnings`.
  FaceAccount faces;
};

// Loads `path`, scales and turns it into the plan frame and validates the result with
// build_mesh().
// Throws ParameterError("scale", ...) for a non-finite or non-positive scale, and
// InputError(file, reason) when the file is missing, a directory, unreadable, empty, in an
// unrecognised or malformed format, has no triangles, NaN/Inf coordinates, only degenerate
// triangles, or more than options.max_triangles triangles. PLY triangle strips, which assimp
// drops, are read by io/ply_strips.hpp instead (its errors name the element and row).
// Thread-safe, but loads are serialised: assimp's logger is process-global.
LoadedMesh load_mesh(const std::filesystem::path& path, const LoadOptions& options = {});

}  // namespace sightline::io
