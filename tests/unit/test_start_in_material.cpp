// A start inside material is refused naming --start (core/geometry/start_in_material.hpp): by
// the winding number as the file winds the surface, so the wall of a thick box and the inside
// of an open, outward-wound body are refused, while a cavity, an inward-wound room (closed or
// with a doorway) and the outside are accepted.
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "core/geometry/start_in_material.hpp"
#include "tests/scenes.hpp"

using namespace sightline;

namespace {

bool refused(const Mesh& mesh, const Vec3& start) {
  try {
    refuse_start_in_material(mesh, start);
    return false;
  } catch (const ParameterError& e) {
    CHECK(e.key() == "start");
    CHECK_THAT(e.what(), Catch::Contains("inside material"));
    return true;
  }
}

}  // namespace

TEST_CASE("a start in the wall of a thick box is refused, in its cavity accepted",
          "[start-in-material]") {
  // Outer shell outwards, inner shell inwards: the wall between them is the solid.
  RawMesh raw = test::box_raw(Vec3::Zero(), Vec3::Constant(3));
  test::append(raw, test::inward(test::box_raw(Vec3::Ones(), Vec3::Constant(2))));
  const Mesh thick = build_mesh(raw);
  CHECK_FALSE(thick.orientation_flipped);
  CHECK(file_winding_number(thick, Vec3(0.5, 1.5, 1.5)) == Approx(1.0).margin(1e-6));
  CHECK(refused(thick, Vec3(0.5, 1.5, 1.5)));
  CHECK(refused(thick, Vec3(2.5, 2.5, 0.2)));
  CHECK_FALSE(refused(thick, Vec3::Constant(1.5)));  // the cavity
  CHECK_FALSE(refused(thick, Vec3(4, 1.5, 1.5)));    // outside
}

TEST_CASE("an inward-wound room is a valid start, an outward-wound solid is not",
          "[start-in-material]") {
  const Vec3 centre = Vec3::Constant(0.5);
  // Closed: build_mesh turns the room outwards, the file's winding still says room.
  const Mesh room = build_mesh(test::inward(test::box_raw(Vec3::Zero(), Vec3::Ones())));
  CHECK(room.orientation_flipped);
  CHECK_FALSE(refused(room, centre));
  CHECK(refused(build_mesh(test::box_raw(Vec3::Zero(), Vec3::Ones())), centre));
  // Open (a 0.2 m doorway): the same answers from the fractional winding number.
  const Mesh open_solid = build_mesh(test::box_with_hole_raw(Vec3::Zero(), Vec3::Ones(), 0.2));
  CHECK_FALSE(open_solid.closed);
  CHECK(refused(open_solid, centre));
  const Mesh open_room =
      build_mesh(test::inward(test::box_with_hole_raw(Vec3::Zero(), Vec3::Ones(), 0.2)));
  CHECK_FALSE(refused(open_room, centre));
  CHECK_FALSE(refused(open_solid, Vec3(2, 0.5, 0.5)));
}
