// Scale robustness: a single triangle, and a cube 1e9 m and 1e-9 m wide, get correct plans.
// Every tolerance in the planner (ray offsets, degeneracy, free-space probes) must be relative
// to the model, so each plan is checked against the independent brute-force coverage count.
#include <catch2/catch.hpp>

#include "core/planner.hpp"
#include "core/geometry/ray_caster.hpp"
#include "tests/brute_force.hpp"
#include "tests/scenes.hpp"

using namespace sightline;

namespace {

// Plans `raw` with default tolerances, then checks status, reported coverage and brute force.
void check_plan(RawMesh raw) {
  const Mesh mesh = build_mesh(std::move(raw));
  PlanOptions o;
  o.sensor.max_incidence_deg = 70;
  o.guards.coverage_target = 0.95;
  o.stop.time_limit_s = 60;
  const Plan plan = plan_inspection(mesh, o);
  INFO("status " << to_string(plan.guards.status) << ", guards " << plan.guards.guards.size());
  // Nothing is hidden in these scenes: all of the surface is reachable.
  CHECK(plan.guards.status == CoverageStatus::Complete);
  CHECK(plan.guards.unreachable_measure == 0.0);
  CHECK(plan.guards.fraction_of_reachable() >= o.guards.coverage_target);
  CHECK(plan.unreachable_guards.empty());
  CHECK(plan.path.size() >= plan.guards.guards.size());
  std::vector<Vec3> guards;
  for (const auto& g : plan.guards.guards) guards.push_back(g.position);
  const RayCaster rc(mesh);
  // Patches are coarser than the brute-force samples; allow a little for their edges.
  CHECK(test::brute_force_coverage(mesh, rc, guards, o.sensor) >= o.guards.coverage_target - 0.03);
}

}  // namespace

TEST_CASE("a one-triangle mesh is planned", "[scales]") {
  RawMesh raw;
  raw.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  raw.triangles = {{0, 1, 2}};
  check_plan(raw);
}

TEST_CASE("a cube 1e9 m wide is planned", "[scales]") {
  check_plan(test::box_raw({0, 0, 0}, {1e9, 1e9, 1e9}));
}

TEST_CASE("a cube 1e-9 m wide is planned", "[scales]") {
  check_plan(test::box_raw({0, 0, 0}, {1e-9, 1e-9, 1e-9}));
}

TEST_CASE("a unit cube far from the origin is planned", "[scales]") {
  // Large coordinates with a small extent: single-precision ray data loses the detail here.
  check_plan(test::box_raw({1e4, 1e4, 1e4}, {1e4 + 1, 1e4 + 1, 1e4 + 1}));
}
