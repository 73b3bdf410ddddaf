// sightline audit: coverage measured on its own surface samples with plain rays, checked on
// analytic scenes and on bad input (the CLI in cli/test_audit_cli.cpp, real files in
// regress/test_audit_agreement.cpp).
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/audit/coverage_audit.hpp"
#include "core/error.hpp"
#include "core/planner.hpp"
#include "io/mesh_loader.hpp"
#include "io/viewpoints_file.hpp"
#include "tests/scenes.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

AuditResult run_audit(const Mesh& mesh, const std::vector<AuditViewpoint>& views,
                      const AuditOptions& o) {
  const RayCaster caster(mesh);
  const FreeSpace space(caster, mesh, mesh.bbox.grown(mesh.bbox.diagonal()), 0.0);
  return audit_coverage(mesh, caster, space, views, o);
}

AuditViewpoint at(double x, double y, double z) {
  AuditViewpoint v;
  v.position = Vec3(x, y, z);
  return v;
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

}  // namespace

TEST_CASE("audit: a cube seen from above at 60 degrees shows exactly its top, 1/6", "[audit]") {
  const Mesh cube = build_mesh(test::box_raw(Vec3(-1, -1, -1), Vec3(1, 1, 1)));
  AuditOptions o;
  o.samples = 20'000;
  o.sensor.max_incidence_deg = 60.0;
  const AuditResult r = run_audit(cube, {at(0.2, -0.1, 10.0)}, o);
  CHECK(r.samples == 20'000);
  CHECK(r.standard_error == binomial_standard_error(r.coverage, r.samples));
  CHECK(r.standard_error > 0.0);
  CHECK(std::abs(r.coverage - 1.0 / 6.0) <= 3 * r.standard_error);
  // Every side and the bottom are seeable from elsewhere; the uncovered surface is one piece.
  CHECK(r.coverable == 1.0);
  REQUIRE(r.gaps.size() == 1);
  CHECK(std::abs(r.gaps[0].area - 20.0) < 0.4);
  CHECK(r.gaps[0].nearest_viewpoint == 0);
  REQUIRE(r.objects.size() == 1);
  CHECK(r.objects[0].name == "box");
  CHECK(r.objects[0].coverage == r.coverage);
}

TEST_CASE("audit: progress counts each stage's samples from 0 to all, and changes nothing",
          "[audit]") {
  const Mesh cube = build_mesh(test::box_raw(Vec3(-1, -1, -1), Vec3(1, 1, 1)));
  AuditOptions o;
  o.samples = 5'000;
  o.sensor.max_incidence_deg = 60.0;
  const std::vector<AuditViewpoint> views = {at(0.2, -0.1, 10.0), at(10.0, 0.1, 0.3)};
  const RayCaster caster(cube);
  const FreeSpace space(caster, cube, cube.bbox.grown(cube.bbox.diagonal()), 0.0);
  std::vector<AuditProgress> calls;  // the calls are serialised: no lock needed
  const AuditResult r = audit_coverage(cube, caster, space, views, o,
                                       [&](const AuditProgress& p) { calls.push_back(p); });
  std::vector<std::string> stages;
  for (const auto& c : calls) {
    if (stages.empty() || stages.back() != c.stage) {
      stages.push_back(c.stage);
      CHECK(c.done == 0);  // each stage starts at 0
    }
    CHECK(c.total == 5'000);
  }
  CHECK(stages == std::vector<std::string>{"visibility", "coverability"});
  for (std::size_t i = 1; i < calls.size(); ++i) {
    const bool same_stage = std::string(calls[i].stage) == calls[i - 1].stage;
    // Within a stage `done` grows; a stage ends at all its samples.
    CHECK(
        (same_stage ? calls[i].done > calls[i - 1].done : calls[i - 1].done == calls[i - 1].total));
  }
  CHECK(calls.back().done == 5'000);
  CHECK(calls.size() <= 2 * 102);  // about every 1%, not every sample
  // The callback only watches: the same result without it.
  const AuditResult plain = audit_coverage(cube, caster, space, views, o);
  CHECK(plain.coverage == r.coverage);
  CHECK(plain.coverable == r.coverable);
  CHECK(plain.state == r.state);
}

TEST_CASE("audit: yaw/pitch viewpoints see only inside their frustum", "[audit]") {
  // A 4 x 4 floor, a camera 1 m above its centre with a 90 x 90 degree frustum.
  const Mesh floor = build_mesh(test::plane_raw(2.0, 0.0, 4));
  AuditOptions o;
  o.samples = 40'000;
  o.sensor.max_incidence_deg = 90.0;
  o.fov_h_deg = o.fov_v_deg = 90.0;
  o.coverability_draws = 0;
  const AuditResult omni = run_audit(floor, {at(0, 0, 1)}, o);
  CHECK(omni.coverage == 1.0);

  test::TempDir dir;
  // Looking straight down: the square |x|, |y| <= 1, a quarter of the floor. Looking along +x:
  // the wedge 1 <= x <= 2, |y| <= x, 3 of 16 m^2.
  write_file(dir.path() / "down.csv", "x,y,z,yaw_deg,pitch_deg\n0,0,1,0,-90\n");
  write_file(dir.path() / "level.csv", "0, 0, 1, 0, 0\n");
  const auto down = io::read_viewpoints(dir.path() / "down.csv");
  REQUIRE(down.size() == 1);
  CHECK(down[0].oriented);
  const AuditResult r_down = run_audit(floor, down, o);
  CHECK(std::abs(r_down.coverage - 0.25) <= 4 * r_down.standard_error);
  const AuditResult r_level = run_audit(floor, io::read_viewpoints(dir.path() / "level.csv"), o);
  CHECK(std::abs(r_level.coverage - 3.0 / 16.0) <= 4 * r_level.standard_error);
  CHECK(r_level.coverage > 0.1);
}

TEST_CASE("audit: a viewpoint inside a solid sees nothing", "[audit]") {
  const Mesh cube = build_mesh(test::box_raw(Vec3(-1, -1, -1), Vec3(1, 1, 1)));
  AuditOptions o;
  o.samples = 5'000;
  o.sensor.two_sided = true;  // so the inside faces would otherwise be visible
  o.sensor.max_incidence_deg = 90.0;
  const AuditResult inside = run_audit(cube, {at(0, 0, 0)}, o);
  CHECK(inside.viewpoints_inside_solid == 1);
  CHECK(inside.coverage == 0.0);
  CHECK(inside.rays == 0);
  const AuditResult outside = run_audit(cube, {at(0, 0, 5)}, o);
  CHECK(outside.viewpoints_inside_solid == 0);
  CHECK(outside.coverage > 0.15);
}

TEST_CASE("audit: a bad viewpoint row names its line", "[audit][io]") {
  test::TempDir dir;
  write_file(dir.path() / "v.csv", "x,y,z\n0,0,1\n\n1,2,zz\n");
  try {
    io::read_viewpoints(dir.path() / "v.csv");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Contains("line 4"));
    CHECK_THAT(std::string(e.what()), Contains("zz"));
  }
  write_file(dir.path() / "w.csv", "0,0,1\n1,2\n");
  CHECK_THROWS_WITH(io::read_viewpoints(dir.path() / "w.csv"), Contains("line 2"));
}
