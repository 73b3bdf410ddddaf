#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "core/geometry/mesh.hpp"
#include "tests/scenes.hpp"

using namespace sightline;

TEST_CASE("a unit cube is closed with area 6 and volume 1", "[mesh]") {
  const Mesh cube = build_mesh(test::box_raw({0, 0, 0}, {1, 1, 1}));
  CHECK(cube.triangle_count() == 12);
  CHECK(cube.vertices.size() == 8);
  CHECK(cube.closed);
  CHECK(cube.surface_area == Approx(6.0));
  CHECK(signed_volume(cube) == Approx(1.0));
}

TEST_CASE("an inside-out closed box is flipped to face outwards", "[mesh]") {
  RawMesh raw = test::box_raw({0, 0, 0}, {2, 2, 2});
  for (auto& t : raw.triangles) std::swap(t[1], t[2]);
  const Mesh box = build_mesh(raw);
  CHECK(box.orientation_flipped);
  CHECK(signed_volume(box) == Approx(8.0));
}

TEST_CASE("duplicate vertices weld and open meshes are not closed", "[mesh]") {
  RawMesh raw;
  raw.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  raw.triangles = {{0, 1, 2}, {3, 4, 5}};
  const Mesh quad = build_mesh(raw);
  CHECK(quad.vertices.size() == 4);
  CHECK(quad.vertices_welded == 2);
  CHECK_FALSE(quad.closed);
  CHECK(quad.surface_area == Approx(1.0));
}

TEST_CASE("degenerate triangles are dropped and counted, not fatal", "[mesh]") {
  RawMesh raw;
  raw.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
  raw.triangles = {{0, 1, 2}, {0, 1, 3}, {1, 1, 2}};
  const Mesh m = build_mesh(raw);
  CHECK(m.triangle_count() == 1);
  CHECK(m.degenerate_dropped == 2);
}

TEST_CASE("bad geometry raises a GeometryError naming the problem", "[mesh]") {
  RawMesh nan;
  nan.vertices = {{0, 0, 0}, {1, 0, 0}, {0, std::nan(""), 0}};
  nan.triangles = {{0, 1, 2}};
  CHECK_THROWS_AS(build_mesh(nan), GeometryError);
  try {
    build_mesh(nan);
  } catch (const GeometryError& e) {
    CHECK(e.triangle() == 0);
  }
  RawMesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}};
  CHECK_THROWS_WITH(build_mesh(flat), Catch::Contains("degenerate"));
  CHECK_THROWS_AS(build_mesh(RawMesh{}), GeometryError);
  RawMesh big = test::box_raw({0, 0, 0}, {1, 1, 1});
  MeshBuildOptions small;
  small.max_triangles = 10;
  CHECK_THROWS_WITH(build_mesh(big, small), Catch::Contains("more than the allowed"));
}
