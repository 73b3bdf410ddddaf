#pragma once
// A loaded file's frame: its up axis and units, from what the file says (assimp's scene
// metadata and root transform) or from the user. The rules are listed in io/mesh_loader.hpp
// and the README ("Up axis and units").
#include <assimp/scene.h>

#include <optional>
#include <string>

#include "core/geometry/up_axis.hpp"
#include "core/math.hpp"

namespace sightline::io {

struct FileFrame {
  UpAxis up;
  std::string up_source;     // "given", "FBX UpAxis", "glTF", "COLLADA <up_axis>", "IFC", "default"
  double scale = 1.0;        // metres per file unit
  std::string scale_source;  // "given", "FBX UnitScaleFactor", "COLLADA <unit>", "default"
  // The transform to use for the root node instead of its own. assimp's COLLADA reader puts the
  // file's <unit> and a turn from <up_axis> to +y into the root node; they are taken back out
  // here (into `scale` and `up`), so that the frame is the file's own and --scale/--up replace
  // them rather than multiply with them.
  std::optional<Eigen::Matrix4d> root_transform;
  Mat3 to_plan_frame() const { return sightline::to_plan_frame(up); }
};

// `scale` and `up`: what the user gave (nullopt: from the file). Throws nothing: a file that
// states something unusable (a non-positive unit, an axis out of range) falls back to the
// default for that part, and `warning` says so.
FileFrame file_frame(const aiScene& scene, std::optional<double> scale, std::optional<UpAxis> up,
                     std::string& warning);

}  // namespace sightline::io
