// The shipped example scenes (scenes/*.obj + *.toml) and the instanced glTF test file.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <toml++/toml.h>

#include "io/mesh_loader.hpp"

using namespace sightline;
namespace fs = std::filesystem;

namespace {

const fs::path kSourceDir = SIGHTLINE_SOURCE_DIR;

// Signed volume of each object, about the object's own first vertex.
std::map<std::string, double> object_volumes(const Mesh& m) {
  std::map<std::string, double> vol;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const Vec3 a = m.corner(t, 0), b = m.corner(t, 1), c = m.corner(t, 2);
    vol[m.object_names[m.object_ids[t]]] += a.dot(b.cross(c)) / 6.0;
  }
  return vol;
}

void check_paper_settings(const fs::path& toml_path) {
  INFO(toml_path.string());
  const toml::table cfg = toml::parse_file(toml_path.string());
  CHECK(cfg["max_range"].value<double>() == 3.0);
  CHECK(cfg["max_incidence"].value<double>() == 45.0);
  CHECK(cfg["margin"].value<double>() == 10.0);
}

}  // namespace

TEST_CASE("two_cubes scene: two closed outward unit cubes, 12 m^2", "[io][scenes]") {
  const auto loaded = io::load_mesh(kSourceDir / "scenes/two_cubes.obj");
  const Mesh& m = loaded.mesh;
  CHECK(m.triangle_count() == 24);
  CHECK(m.closed);
  CHECK_FALSE(m.orientation_flipped);
  CHECK(m.surface_area == Approx(12.0));
  REQUIRE(m.object_names.size() == 2);
  for (const auto& [name, v] : object_volumes(m)) {
    INFO(name);
    CHECK(v == Approx(1.0));  // positive: faces point outwards
  }
  check_paper_settings(kSourceDir / "scenes/two_cubes.toml");
}

TEST_CASE("cubes_and_tetrahedra scene: 4 cubes + 3 tetrahedra, closed, outward", "[io][scenes]") {
  const auto loaded = io::load_mesh(kSourceDir / "scenes/cubes_and_tetrahedra.obj");
  const Mesh& m = loaded.mesh;
  CHECK(m.triangle_count() == 4 * 12 + 3 * 4);
  CHECK(m.closed);
  CHECK_FALSE(m.orientation_flipped);
  // Tetrahedra are inscribed in 1.5 m cubes: edge 1.5 sqrt 2, area sqrt(3) edge^2, volume 1.5^3/3.
  CHECK(m.surface_area == Approx(4 * 6.0 + 3 * std::sqrt(3.0) * 4.5));
  CHECK(signed_volume(m) == Approx(4 * 1.0 + 3 * 1.125));
  const auto vols = object_volumes(m);
  REQUIRE(vols.size() == 7);
  for (const auto& [name, v] : vols) {
    INFO(name);
    CHECK(v == Approx(name.rfind("cube", 0) == 0 ? 1.0 : 1.125));
  }
  CHECK(m.bbox.min.isApprox(Vec3(0, 0, 0)));
  CHECK(m.bbox.max.isApprox(Vec3(6, 6, 3)));
  check_paper_settings(kSourceDir / "scenes/cubes_and_tetrahedra.toml");
}

TEST_CASE("a glTF mesh referenced by three nodes becomes three placed objects", "[io][gltf]") {
  // tests/data/instanced_triangle.gltf: triangle (0,0,0) (1,0,0) (0,1,0) used by instance_a
  // (no transform), instance_b (+3 x) and instance_c (+10 x under a parent "group" at +5 z).
  // glTF is +y up: the plan frame has (x, y, z)_file -> (x, -z, y).
  const auto loaded = io::load_mesh(kSourceDir / "tests/data/instanced_triangle.gltf");
  const Mesh& m = loaded.mesh;
  CHECK(to_string(loaded.up) == "+y");
  CHECK(m.triangle_count() == 3);  // 3 x the single unique triangle
  REQUIRE(m.object_names.size() == 3);
  CHECK(m.surface_area == Approx(1.5));
  CHECK(m.bbox.min.isApprox(Vec3(0, -5, 0)));
  CHECK(m.bbox.max.isApprox(Vec3(11, 0, 1)));
  std::map<std::string, Aabb> boxes;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) boxes[m.object_names[m.object_ids[t]]].add(m.corner(t, k));
  }
  CHECK(boxes["instance_a"].min.isApprox(Vec3(0, 0, 0)));
  CHECK(boxes["instance_b"].min.isApprox(Vec3(3, 0, 0)));
  CHECK(boxes["instance_c"].min.isApprox(Vec3(10, -5, 0)));  // parent transform accumulated
  CHECK(boxes["instance_c"].max.isApprox(Vec3(11, -5, 1)));
}
