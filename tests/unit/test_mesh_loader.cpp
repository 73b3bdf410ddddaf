#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/error.hpp"
#include "io/mesh_loader.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;
using io::load_mesh;
using io::LoadOptions;

namespace {

const std::filesystem::path kScenes = std::filesystem::path(SIGHTLINE_SOURCE_DIR) / "scenes";

// The reason of the InputError that loading `path` raises ("" if it loads).
std::string load_error(const std::filesystem::path& path, const LoadOptions& opt = {}) {
  try {
    load_mesh(path, opt);
  } catch (const InputError& e) {
    CHECK(e.file() == path.string());  // every failure names the file
    return e.reason();
  }
  return "";
}

// A regular tetrahedron inscribed in the unit cube, faces counter-clockwise from outside.
constexpr double kTetraArea = 3.4641016151377544;  // sqrt(3) * (sqrt 2)^2

const char* kTetraStlAscii = R"(solid tetra
facet normal 0 0 0
 outer loop
  vertex 1 0 1
  vertex 1 1 0
  vertex 0 1 1
 endloop
endfacet
facet normal 0 0 0
 outer loop
  vertex 0 0 0
  vertex 0 1 1
  vertex 1 1 0
 endloop
endfacet
facet normal 0 0 0
 outer loop
  vertex 0 0 0
  vertex 1 0 1
  vertex 0 1 1
 endloop
endfacet
facet normal 0 0 0
 outer loop
  vertex 0 0 0
  vertex 1 1 0
  vertex 1 0 1
 endloop
endfacet
endsolid tetra
)";

std::string tetra_stl_binary() {
  const float tris[4][9] = {{1, 0, 1, 1, 1, 0, 0, 1, 1},
                            {0, 0, 0, 0, 1, 1, 1, 1, 0},
                            {0, 0, 0, 1, 0, 1, 0, 1, 1},
                            {0, 0, 0, 1, 1, 0, 1, 0, 1}};
  std::string s(80, ' ');  // header must not start with "solid"
  const std::uint32_t n = 4;
  s.append(reinterpret_cast<const char*>(&n), 4);  // little-endian host assumed (x86/ARM)
  for (const auto& t : tris) {
    const float normal[3] = {0, 0, 0};
    s.append(reinterpret_cast<const char*>(normal), sizeof normal);
    s.append(reinterpret_cast<const char*>(t), sizeof t);
    s.append(2, '\0');  // attribute byte count
  }
  return s;
}

// Unit cube as six quads, outward-facing; 0-based vertex ids for OFF/PLY.
const char* kCubeVertices = "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n";
const char* kCubeQuads = "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";

}  // namespace

TEST_CASE("units convert to metres", "[io]") {
  CHECK(io::units_to_metres("mm") == 0.001);
  CHECK(io::units_to_metres("cm") == 0.01);
  CHECK(io::units_to_metres("m") == 1.0);
  CHECK(io::units_to_metres("in") == Approx(0.0254));
  CHECK(io::units_to_metres("ft") == Approx(0.3048));
  CHECK_THROWS_AS(io::units_to_metres("yd"), ParameterError);
  CHECK_THROWS_AS(io::units_to_metres("MM"), ParameterError);
  try {
    io::units_to_metres("furlong");
  } catch (const ParameterError& e) {
    CHECK(e.key() == "units");
  }
}

TEST_CASE("scale multiplies coordinates and must be finite and positive", "[io]") {
  LoadOptions mm;
  mm.scale = io::units_to_metres("mm");
  const auto loaded = load_mesh(kScenes / "two_cubes.obj", mm);
  CHECK(loaded.mesh.surface_area == Approx(12e-6));
  CHECK(loaded.mesh.bbox.max.x() == Approx(0.003));
  CHECK(loaded.load_ms >= 0.0);
  for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    LoadOptions o;
    o.scale = bad;
    CHECK_THROWS_AS(load_mesh(kScenes / "two_cubes.obj", o), ParameterError);
  }
}

TEST_CASE("filesystem problems are InputErrors naming the file", "[io]") {
  test::TempDir dir;
  CHECK_THAT(load_error(dir.path() / "nope.obj"), Catch::Contains("no such file"));
  CHECK_THAT(load_error(dir.path()), Catch::Contains("directory"));
  CHECK_THAT(load_error(dir.write("empty.obj", "")), Catch::Contains("empty"));
  const auto unknown = dir.write("notes.xyz", "this is not a mesh in any format\n");
  CHECK_FALSE(load_error(unknown).empty());
  if (::geteuid() != 0) {  // root reads anything, so the check cannot be provoked
    const auto locked = dir.write("locked.obj", "v 0 0 0\n");
    std::filesystem::permissions(locked, std::filesystem::perms::none);
    CHECK_THAT(load_error(locked), Catch::Contains("permission"));
  } else {
    WARN("running as root: unreadable-file check skipped");
  }
}

TEST_CASE("NaN coordinates are refused with the triangle index", "[io]") {
  test::TempDir dir;
  const auto f = dir.write("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 nan 1\nf 1 2 3\nf 1 2 4\n");
  const std::string why = load_error(f);
  CHECK_THAT(why, Catch::Contains("NaN"));
  CHECK_THAT(why, Catch::Contains("triangle 1"));
}

TEST_CASE("ASCII and binary STL load the same closed tetrahedron", "[io]") {
  test::TempDir dir;
  for (const auto& path :
       {dir.write("ascii.stl", kTetraStlAscii), dir.write("binary.stl", tetra_stl_binary())}) {
    INFO(path.filename().string());
    const auto loaded = load_mesh(path);
    CHECK(loaded.mesh.triangle_count() == 4);
    CHECK(loaded.mesh.vertices.size() == 4);  // STL repeats corners; welding joins them
    CHECK(loaded.mesh.closed);
    CHECK_FALSE(loaded.mesh.orientation_flipped);
    CHECK(loaded.mesh.surface_area == Approx(kTetraArea));
  }
}

TEST_CASE("OFF and PLY quads are triangulated into a closed cube", "[io]") {
  test::TempDir dir;
  const auto off = dir.write("cube.off", std::string("OFF\n# a comment\n8 6 12\n") +
                                             kCubeVertices + kCubeQuads);
  const auto ply = dir.write(
      "cube.ply", std::string("ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\n"
                              "property float y\nproperty float z\nelement face 6\n"
                              "property list uchar int vertex_indices\nend_header\n") +
                      kCubeVertices + kCubeQuads);
  for (const auto& path : {off, ply}) {
    INFO(path.filename().string());
    const auto loaded = load_mesh(path);
    CHECK(loaded.mesh.triangle_count() == 12);
    CHECK(loaded.mesh.closed);
    CHECK(loaded.mesh.surface_area == Approx(6.0));
    CHECK(signed_volume(loaded.mesh) == Approx(1.0));
  }
}

TEST_CASE("headers declaring impossible element counts are refused before allocating", "[io]") {
  test::TempDir dir;
  // Like assimp's invalid/OutOfMemory.off: assimp would zero-fill ~40 GB for this header.
  const auto off = dir.write("huge.off", std::string("OFF\n3535352353 6 0\n") + kCubeVertices +
                                             kCubeQuads);
  CHECK_THAT(load_error(off), Catch::Contains("corrupt header"));
  const auto ply = dir.write(
      "huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3000000000\n"
                  "property float x\nproperty float y\nproperty float z\nend_header\n");
  CHECK_THAT(load_error(ply), Catch::Contains("corrupt header"));
}

TEST_CASE("polygons are triangulated", "[io]") {
  test::TempDir dir;
  // A regular-ish hexagon as one face: 4 triangles, area of the polygon.
  const auto f = dir.write("hex.obj",
                           "v 2 0 0\nv 1 1.5 0\nv -1 1.5 0\nv -2 0 0\nv -1 -1.5 0\nv 1 -1.5 0\n"
                           "f 1 2 3 4 5 6\n");
  const auto loaded = load_mesh(f);
  CHECK(loaded.mesh.triangle_count() == 4);
  CHECK(loaded.mesh.surface_area == Approx(9.0));  // 2 trapezoids of (4 + 2) / 2 * 1.5
  CHECK_FALSE(loaded.mesh.closed);
}

TEST_CASE("points and lines are dropped with a warning, alone they are an error", "[io]") {
  test::TempDir dir;
  const auto lines = dir.write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n");
  CHECK_THAT(load_error(lines), Catch::Contains("no triangles"));
  const auto mixed = dir.write("mixed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 1 2\nl 2 3\n");
  const auto loaded = load_mesh(mixed);
  CHECK(loaded.mesh.triangle_count() == 1);
  CHECK(loaded.points_lines_dropped == 2);
  bool warned = false;
  for (const auto& w : loaded.warnings) warned |= w.find("point and line") != std::string::npos;
  CHECK(warned);
}

TEST_CASE("geometry problems from build_mesh become InputErrors naming the file", "[io]") {
  test::TempDir dir;
  const auto flat = dir.write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  CHECK_THAT(load_error(flat), Catch::Contains("degenerate"));
}

TEST_CASE("the triangle limit is checked and says how to raise it", "[io]") {
  LoadOptions small;
  small.max_triangles = 10;
  const std::string why = load_error(kScenes / "two_cubes.obj", small);
  CHECK_THAT(why, Catch::Contains("24 triangles"));
  CHECK_THAT(why, Catch::Contains("--max-triangles"));
  small.max_triangles = 24;
  CHECK(load_mesh(kScenes / "two_cubes.obj", small).mesh.triangle_count() == 24);
}

TEST_CASE("face counts in headers are checked against the limit before import", "[io]") {
  test::TempDir dir;
  LoadOptions small;
  small.max_triangles = 3;
  const auto stl = dir.write("tetra.stl", tetra_stl_binary());
  const auto off = dir.write("cube.off", std::string("OFF\n8 6 12\n") + kCubeVertices + kCubeQuads);
  for (const auto& path : {stl, off}) {
    INFO(path.filename().string());
    const std::string why = load_error(path, small);
    CHECK_THAT(why, Catch::Contains("header declares"));
    CHECK_THAT(why, Catch::Contains("--max-triangles"));
  }
  small.max_triangles = 4;
  CHECK(load_mesh(stl, small).mesh.triangle_count() == 4);
}
