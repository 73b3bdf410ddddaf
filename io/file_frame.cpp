#include "io/file_frame.hpp"

#include <cmath>
#include <cstdint>
#include <string_view>

namespace sightline::io {
namespace {

// assimp's AI_METADATA_SOURCE_FORMAT: the importer's name ("glTF2 Importer", ...).
std::string source_format(const aiScene& scene) {
  aiString s;
  if (scene.mMetaData != nullptr && scene.mMetaData->Get("SourceAsset_Format", s)) {
    return s.C_Str();
  }
  return "";
}

bool starts_with(const std::string& s, std::string_view prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// The FBX importer's metadata: UpAxis 0/1/2 with UpAxisSign +-1.
std::optional<UpAxis> metadata_up(const aiScene& scene) {
  if (scene.mMetaData == nullptr) return std::nullopt;
  std::int32_t axis = -1;
  std::int32_t sign = 1;
  if (!scene.mMetaData->Get("UpAxis", axis) || axis < 0 || axis > 2) return std::nullopt;
  scene.mMetaData->Get("UpAxisSign", sign);
  return UpAxis{axis, sign < 0 ? -1 : 1};
}

// FBX's UnitScaleFactor: centimetres per file unit.
std::optional<double> metadata_metres_per_unit(const aiScene& scene) {
  if (scene.mMetaData == nullptr) return std::nullopt;
  float f = 0.0F;
  double d = 0.0;
  if (scene.mMetaData->Get("UnitScaleFactor", f)) return 0.01 * static_cast<double>(f);
  if (scene.mMetaData->Get("UnitScaleFactor", d)) return 0.01 * d;
  return std::nullopt;
}

// assimp's COLLADA reader sets the root node to unit * T, T the turn from the file's
// <up_axis> to +y (identity for Y_UP). Returns the unit and the file's up axis when the root is
// of that form, nullopt otherwise.
struct ColladaRoot {
  double unit;
  UpAxis up;
};
std::optional<ColladaRoot> collada_root(const aiScene& scene) {
  if (scene.mRootNode == nullptr) return std::nullopt;
  const aiMatrix4x4& m = scene.mRootNode->mTransformation;
  Mat3 a;
  a << m.a1, m.a2, m.a3, m.b1, m.b2, m.b3, m.c1, m.c2, m.c3;
  if (m.a4 != 0 || m.b4 != 0 || m.c4 != 0 || m.d1 != 0 || m.d2 != 0 || m.d3 != 0 || m.d4 != 1) {
    return std::nullopt;
  }
  const double det = a.determinant();
  if (!(det > 0.0) || !std::isfinite(det)) return std::nullopt;
  const double unit = std::cbrt(det);
  const Mat3 t = a / unit;
  // A signed permutation (assimp writes exact 0 and +-1, in float).
  for (int r = 0; r < 3; ++r) {
    int ones = 0;
    for (int c = 0; c < 3; ++c) {
      const double v = std::abs(t(r, c));
      if (std::abs(v - 1.0) < 1e-6) {
        ++ones;
      } else if (v > 1e-6) {
        return std::nullopt;
      }
    }
    if (ones != 1) return std::nullopt;
  }
  // T * up = +y: the file's up is T's second row.
  for (int c = 0; c < 3; ++c) {
    if (std::abs(t(1, c)) > 0.5) return ColladaRoot{unit, UpAxis{c, t(1, c) > 0 ? 1 : -1}};
  }
  return std::nullopt;
}

}  // namespace

FileFrame file_frame(const aiScene& scene, std::optional<double> scale, std::optional<UpAxis> up,
                     std::string& warning) {
  FileFrame f;
  const std::string format = source_format(scene);
  std::optional<double> file_unit;
  std::string unit_source;
  std::optional<UpAxis> file_up;
  std::string up_source;
  if (starts_with(format, "Collada")) {
    if (const auto root = collada_root(scene)) {
      f.root_transform = Eigen::Matrix4d::Identity();
      file_unit = root->unit;
      unit_source = "COLLADA <unit>";
      file_up = root->up;
      up_source = "COLLADA <up_axis>";
    } else {
      // Not the form assimp writes: keep its root, which delivers the model +y up.
      file_up = UpAxis{1, 1};
      up_source = "COLLADA <up_axis>";
      warning =
          "the COLLADA root transform is not a unit times an axis turn; the model is "
          "taken as assimp delivers it (+y up, metres)";
    }
  } else if (const auto meta = metadata_up(scene)) {
    file_up = meta;
    up_source = "FBX UpAxis";
  } else if (starts_with(format, "glTF")) {
    file_up = UpAxis{1, 1};
    up_source = "glTF";
  } else if (starts_with(format, "Industry Foundation Classes")) {
    file_up = UpAxis{1, 1};
    up_source = "IFC";
  }
  if (!file_unit) {
    if (const auto u = metadata_metres_per_unit(scene)) {
      if (std::isfinite(*u) && *u > 0.0) {
        file_unit = u;
        unit_source = "FBX UnitScaleFactor";
      } else {
        warning =
            "the file's UnitScaleFactor is not a positive number; 1 unit = 1 m assumed "
            "(give --units or --scale)";
      }
    }
  }
  if (scale) {
    f.scale = *scale;
    f.scale_source = "given";
  } else if (file_unit) {
    f.scale = *file_unit;
    f.scale_source = unit_source;
  } else {
    f.scale_source = "default";
  }
  if (up) {
    f.up = *up;
    f.up_source = "given";
  } else if (file_up) {
    f.up = *file_up;
    f.up_source = up_source;
  } else {
    f.up = UpAxis{2, 1};
    f.up_source = "default";
  }
  return f;
}

}  // namespace sightline::io
