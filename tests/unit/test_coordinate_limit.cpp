// The coordinate limit (core/geometry/coordinate_limit.hpp): the mesh builder and the ray
// caster refuse points beyond +-1e15 m with a GeometryError, so nothing reaches Embree with a
// ray it asserts on (a 2e18 origin aborted the process).
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "core/geometry/coordinate_limit.hpp"
#include "core/geometry/ray_caster.hpp"
#include "tests/scenes.hpp"

using namespace sightline;

TEST_CASE("within_coordinate_limit", "[coordinate-limit]") {
  CHECK(within_coordinate_limit(Vec3(1e15, -1e15, 0)));
  CHECK_FALSE(within_coordinate_limit(Vec3(1.0000001e15, 0, 0)));
  CHECK_FALSE(within_coordinate_limit(Vec3(0, std::nan(""), 0)));
  CHECK_FALSE(within_coordinate_limit(Vec3(0, 0, -kInf)));
}

TEST_CASE("the ray caster refuses rays beyond the coordinate limit", "[coordinate-limit]") {
  const Mesh cube = build_mesh(test::box_raw(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  const RayCaster rc(cube);
  const Vec3 far(2e18, 0.5, 0.5), outside(2, 0.5, 0.5), inside(0.5, 0.5, 0.5);
  CHECK(rc.occluded(outside, inside));  // the answers within the limit are unchanged
  CHECK_FALSE(rc.occluded(outside, Vec3(3, 0.5, 0.5)));
  CHECK(rc.occluded(Vec3(9e14, 0.5, 0.5), inside));
  CHECK_THROWS_AS(rc.occluded(far, inside), GeometryError);
  CHECK_THROWS_WITH(rc.occluded(inside, far), Catch::Contains("beyond +-1e15 m"));
  const Segment segments[] = {{outside, inside}, {far, inside}};
  std::uint8_t blocked[2] = {};
  for (auto mode :
       {OcclusionBatchMode::Single, OcclusionBatchMode::Stream, OcclusionBatchMode::Packet16}) {
    RayCaster caster(cube);
    caster.set_batch_mode(mode);
    CHECK_THROWS_AS(caster.occluded(segments, blocked), GeometryError);
  }
  CHECK_THROWS_AS(rc.first_hit(Ray{far, Vec3(-1, 0, 0)}), GeometryError);
  CHECK_THROWS_AS(rc.first_hit(Ray{outside, Vec3(std::nan(""), 0, 0)}), GeometryError);
  CHECK(rc.first_hit(Ray{outside, Vec3(-1, 0, 0)}).hit());
  CHECK_THROWS_AS(rc.distance_to_surface(far), GeometryError);
  const Vec3f origins[] = {Vec3f(3e18f, 0, 0)};
  std::uint8_t one = 0;
  CHECK_THROWS_AS(rc.occluded_to_local(inside - rc.origin_offset(), origins, {&one, 1}),
                  GeometryError);
}

TEST_CASE("the mesh builder refuses a vertex beyond the coordinate limit", "[coordinate-limit]") {
  RawMesh raw = test::box_raw(Vec3(0, 0, 0), Vec3(1, 1, 1));
  raw.vertices[3].x() = 2e15;
  CHECK_THROWS_WITH(build_mesh(raw),
                    Catch::Contains("beyond +-1e15 m") && Catch::Contains("(triangle "));
  raw.vertices[3].x() = 9e14;  // a huge but representable model
  CHECK_NOTHROW(build_mesh(raw));
}
