#pragma once
// Small files for tests: reading one back whole, the repository's own files, and the text of
// tiny meshes the CLI tests write.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace sightline::test {

// The file's bytes ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// A file of the source tree by its path from the top ("scenes/two_cubes.obj").
inline std::string source_path(const std::string& relative) {
  return std::string(SIGHTLINE_SOURCE_DIR) + "/" + relative;
}

// The paper's two-cube scene.
inline const std::string kTwoCubesObj = source_path("scenes/two_cubes.obj");

// The unit cube [x, x+1] x [0, 1] x [0, 1] as an OBJ of six outward quads.
inline std::string cube_obj(double x = 0.0) {
  std::ostringstream s;
  for (int i = 0; i < 8; ++i) {
    s << "v " << x + (i & 1) << " " << ((i >> 1) & 1) << " " << ((i >> 2) & 1) << "\n";
  }
  s << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  return s.str();
}

// The unit cube as an OBJ of twelve triangles.
inline constexpr const char* kCubeTrianglesObj =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
    "f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\n"
    "f 1 5 3\nf 3 5 7\nf 2 4 6\nf 4 8 6\n";

}  // namespace sightline::test
