// Which way the surface faces, from where the robot can go (core/free_space/facing.hpp): known
// answers on cubes wound either way, seen from outside and from a start inside, and a sheet.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <utility>

#include "core/free_space/facing.hpp"
#include "core/planner.hpp"
#include "tests/scenes.hpp"

using namespace sightline;

namespace {

// A closed cube wound either way (build_mesh left as it is).
Mesh cube(bool outward) {
  MeshBuildOptions b;
  b.orient_closed_outwards = false;
  RawMesh raw = test::box_raw(Vec3::Zero(), Vec3::Ones());
  return build_mesh(outward ? raw : test::inward(raw), b);
}

FacingVotes votes(const Mesh& mesh, const ReachableOptions& o = {}) {
  const RayCaster rc(mesh);
  const PatchSet patches = make_patches(mesh, 0.25);
  const ReachableSpace space(mesh, mesh.bbox.grown(1.0), 0.05, o);
  return facing_votes(mesh, rc, patches, space);
}

}  // namespace

TEST_CASE("facing: a cube faces the robot outside when wound outwards, away when inwards",
          "[free_space][facing]") {
  const FacingVotes out = votes(cube(true));
  CHECK_FALSE(out.any_away());
  CHECK(out.front[0] == Approx(6.0));  // every patch (16 per face) probed, open in front only
  CHECK(out.back[0] == 0.0);
  const FacingVotes in = votes(cube(false));
  CHECK(in.away[0] == 1);
  CHECK(in.front[0] == 0.0);
  CHECK(in.back[0] == Approx(6.0));
  // An open cube (a 0.1 m hole, sealed for this robot), wound inwards: the same answer.
  const FacingVotes holed =
      votes(build_mesh(test::inward(test::box_with_hole_raw(Vec3::Zero(), Vec3::Ones(), 0.1))));
  CHECK(holed.away[0] == 1);
  CHECK(holed.back[0] > 5.9);
}

TEST_CASE(
    "facing: from a start inside, the inward-wound cube faces the robot and the outward "
    "one away",
    "[free_space][facing]") {
  ReachableOptions o;
  o.start = Vec3::Constant(0.5);
  // Patches next to an edge probe along the wall beside them, inside its clearance band: open on
  // neither side (a quarter of the area at these sizes). The rest decide.
  const FacingVotes in = votes(cube(false), o);
  CHECK_FALSE(in.any_away());
  CHECK(in.front[0] >= 4.0);
  CHECK(in.back[0] == 0.0);
  const FacingVotes out = votes(cube(true), o);
  CHECK(out.away[0] == 1);
  CHECK(out.back[0] >= 4.0);
  CHECK(out.front[0] == 0.0);
}

TEST_CASE("facing: a sheet open on both sides, and a cube inside a sealed box, are left alone",
          "[free_space][facing]") {
  const FacingVotes sheet = votes(build_mesh(test::plane_raw(0.5)));
  CHECK_FALSE(sheet.any_away());
  CHECK(sheet.front[0] == 0.0);
  CHECK(sheet.back[0] == 0.0);
  // Object 1, a cube inside a closed box: neither side reaches the robot outside.
  RawMesh raw = test::box_raw(Vec3::Zero(), Vec3::Ones());
  test::append(raw, test::box_raw(Vec3::Constant(0.4), Vec3::Constant(0.6)));
  const FacingVotes nested = votes(build_mesh(raw));
  CHECK_FALSE(nested.any_away());
  CHECK(nested.front[1] == 0.0);
  CHECK(nested.back[1] == 0.0);
}

TEST_CASE("a cube wound inwards plans like the cube wound outwards, with a warning",
          "[planner][facing]") {
  PlanOptions o;
  o.sensor.max_range = 3.0;
  o.patches.patch_size = 0.25;
  o.seed = 5;
  const Plan out = plan_inspection(cube(true), o);
  REQUIRE(out.guards.status == CoverageStatus::Complete);
  CHECK(out.warnings.empty());
  for (const bool holed : {false, true}) {
    INFO((holed ? "open" : "closed") << " cube wound inwards");
    const Mesh mesh =
        holed ? build_mesh(test::inward(test::box_with_hole_raw(Vec3::Zero(), Vec3::Ones(), 0.05)))
              : cube(false);
    const Plan in = plan_inspection(mesh, o);
    CHECK(in.guards.status == CoverageStatus::Complete);
    CHECK(in.guards.fraction() >= 0.99);
    CHECK(in.guards.unreachable_measure == 0.0);
    CHECK(in.guards.guards.size() <= out.guards.guards.size() + 1);
    REQUIRE(in.warnings.size() == 1);
    CHECK(in.warnings[0].find("flipped") != std::string::npos);
    for (const auto& p : in.patches.patches)
      CHECK(p.normal.dot(p.centre - Vec3::Constant(0.5)) > 0);
  }
}
