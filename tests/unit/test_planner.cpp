// The whole planner: guards joined into a collision-free path, checked independently with
// plain ray and distance queries.
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "core/planner.hpp"
#include "core/geometry/ray_caster.hpp"
#include "tests/scenes.hpp"

using namespace sightline;

namespace {

// Every segment: no surface crossed, and clearance kept at samples every clearance/10.
void check_path_is_valid(const Mesh& mesh, const Plan& plan, double clearance) {
  const RayCaster rc(mesh);
  for (std::size_t i = 0; i + 1 < plan.path.size(); ++i) {
    const Vec3 a = plan.path[i], b = plan.path[i + 1];
    CHECK_FALSE(rc.occluded(a, b));
    CHECK(plan.workspace.contains(a));
    if (clearance > 0) {
      const int steps = std::max(1, static_cast<int>((b - a).norm() / (clearance / 10)));
      for (int s = 0; s <= steps; ++s) {
        const Vec3 p = a + (b - a) * (static_cast<double>(s) / steps);
        REQUIRE(rc.distance_to_surface(p) >= clearance - 1e-6);
      }
    }
  }
}

double polyline_sum(const std::vector<Vec3>& p) {
  double s = 0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) s += (p[i + 1] - p[i]).norm();
  return s;
}

RawMesh cluttered() {
  RawMesh raw = test::box_raw({0, 0, 0}, {1, 1, 1});
  test::append(raw, test::box_raw({2, 0, 0}, {3, 1, 2}));
  test::append(raw, test::box_raw({0, 2, 0}, {1, 3, 1.5}));
  test::append(raw, test::box_raw({2, 2, 0.5}, {3.5, 3, 1}));
  return raw;
}

}  // namespace

TEST_CASE("a plan's path is collision-free, keeps clearance and visits every guard",
          "[planner]") {
  const Mesh mesh = build_mesh(cluttered());
  PlanOptions o;
  o.sensor.max_incidence_deg = 60;
  o.sensor.max_range = 3.0;
  o.free_space.clearance = 0.2;
  o.free_space.margin = 1.5;
  o.patches.patch_size = 0.1;
  for (bool closed : {false, true}) {
    o.route.closed = closed;
    const Plan plan = plan_inspection(mesh, o);
    REQUIRE(plan.guards.guards.size() >= 4);
    CHECK(plan.unreachable_guards.empty());
    check_path_is_valid(mesh, plan, o.free_space.clearance);
    CHECK(plan.path_length == Approx(polyline_sum(plan.path)));
    // The path passes exactly through every guard, each marked once, in tour order.
    std::vector<std::size_t> visits;
    for (std::size_t i = 0; i < plan.path.size(); ++i) {
      if (plan.path_guard[i] >= 0) {
        const auto g = static_cast<std::size_t>(plan.path_guard[i]);
        CHECK(plan.path[i] == plan.guards.guards[g].position);
        visits.push_back(g);
      }
    }
    CHECK(visits == plan.tour);
    std::vector<std::size_t> sorted = plan.tour;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t g = 0; g < sorted.size(); ++g) CHECK(sorted[g] == g);
    CHECK(sorted.size() == plan.guards.guards.size());
    CHECK(plan.path.front() == plan.start);
    if (closed) CHECK(plan.path.back() == plan.start);
    CHECK(plan.tour_stats.improved_length <= plan.tour_stats.mst_preorder_length + 1e-9);
    CHECK(plan.tour_stats.lower_bound <= plan.tour_stats.improved_length + 1e-9);
    CHECK(plan.path_length <= plan.tour_stats.improved_length + 1e-9);  // shortcuts only shorten
  }
}

TEST_CASE("a sealed cavity gets no guard and its surface is unreachable, classified up front",
          "[planner]") {
  // A hollow box (outer shell facing out, cavity walls facing in) next to a plain cube.
  RawMesh raw = test::box_raw({0, 0, 0}, {3, 3, 3});
  RawMesh cavity = test::box_raw({0.5, 0.5, 0.5}, {2.5, 2.5, 2.5});
  for (auto& t : cavity.triangles) std::swap(t[1], t[2]);
  test::append(raw, cavity);
  test::append(raw, test::box_raw({5, 0, 0}, {6, 1, 1}));
  const Mesh mesh = build_mesh(raw);
  REQUIRE(mesh.closed);
  PlanOptions o;
  o.sensor.max_incidence_deg = 70;
  o.free_space.margin = 1.0;
  o.patches.patch_size = 0.25;
  o.guards.coverage_target = 1.0;
  o.route.start = Vec3(4.0, -0.5, 0.5);
  const Plan plan = plan_inspection(mesh, o);
  // The cavity walls (area 6 * 4 = 24) are seen only from inside, which the start cannot
  // reach: no guard is placed there (none to drop) and the cavity is unreachable surface.
  CHECK(plan.unreachable_guards.empty());
  for (const auto& g : plan.guards.guards) {
    CHECK_FALSE((g.position.minCoeff() > 0.5 && g.position.maxCoeff() < 2.5));
  }
  CHECK(plan.guards.unreachable_measure == Approx(24.0).epsilon(0.02));
  // Classified before the loop: no round is spent on a cavity patch.
  // Every round placed one guard: kept, pruned as redundant, merged away (two became one) or
  // dropped into the slack above the target.
  CHECK(plan.guards.rounds == plan.guards.guards.size() + plan.guards.pruned +
                                  plan.guards.merge.merges + plan.guards.merge.dropped);
  CHECK(plan.guards.fraction_of_reachable() >= 0.99);
  CHECK(plan.guards.status == CoverageStatus::Partial);
  for (const auto& g : plan.guards.guards) CHECK(g.position.x() > -1.1);
  check_path_is_valid(mesh, plan, 0.0);
}

TEST_CASE("a maze where straight lines are blocked still gets a valid path", "[planner]") {
  // Three parallel walls with gaps at alternating ends: a serpentine corridor.
  RawMesh raw = test::box_raw({-0.1, -3, 0}, {0.1, 2, 2});
  test::append(raw, test::box_raw({1.9, -2, 0}, {2.1, 3, 2}));
  test::append(raw, test::box_raw({3.9, -3, 0}, {4.1, 2, 2}));
  const Mesh mesh = build_mesh(raw);
  PlanOptions o;
  o.sensor.max_incidence_deg = 60;
  o.sensor.max_range = 2.5;
  o.free_space.clearance = 0.15;
  o.free_space.workspace = Aabb{{-1.5, -3, 0.2}, {5.5, 3, 1.8}};
  o.patches.patch_size = 0.2;
  o.guards.coverage_target = 0.9;
  const Plan plan = plan_inspection(mesh, o);
  REQUIRE(plan.guards.guards.size() >= 4);
  CHECK(plan.unreachable_guards.empty());
  check_path_is_valid(mesh, plan, o.free_space.clearance);
}

TEST_CASE("a start in blocked space is rejected with the flag's name", "[planner]") {
  const Mesh mesh = build_mesh(test::box_raw({0, 0, 0}, {1, 1, 1}));
  PlanOptions o;
  o.route.start = Vec3(0.5, 0.5, 1.0 + 1e-4);  // closer to the top face than the clearance
  CHECK_THROWS_WITH(plan_inspection(mesh, o), Catch::Contains("invalid start:"));
  o.route.start = Vec3(0.5, 0.5, 50.0);  // outside the workspace
  CHECK_THROWS_WITH(plan_inspection(mesh, o), Catch::Contains("invalid start:"));
}

TEST_CASE("stop.cancel ends guard selection with status stopped: guards so far, no path or bound",
          "[planner]") {
  const Mesh mesh = build_mesh(cluttered());
  PlanOptions o;
  o.sensor.max_incidence_deg = 60;
  o.sensor.max_range = 3.0;
  o.free_space.margin = 1.5;
  o.patches.patch_size = 0.1;
  o.improve.prune = false;      // so the count is exactly the rounds run before the stop
  o.report.guard_bound = true;  // asked for, skipped: the caller wants to be done
  o.report.audit_samples = 1000;
  for (GuardMethod method : {GuardMethod::Randomized, GuardMethod::Greedy}) {
    o.selector.method = method;
    o.selector.greedy_pool = 500;
    int asked = 0;
    o.stop.cancel = [&asked] { return ++asked == 3; };  // two rounds, then stop
    const Plan plan = plan_inspection(mesh, o);
    CHECK(asked == 3);
    CHECK(plan.guards.status == CoverageStatus::Stopped);
    CHECK(std::string(to_string(plan.guards.status)) == "stopped");
    // Randomized rounds always add a guard; greedy rounds can re-queue a stale gain instead.
    if (method == GuardMethod::Randomized) CHECK(plan.guards.guards.size() == 2);
    else CHECK(plan.guards.guards.size() <= 2);
    CHECK(plan.path.empty());
    CHECK(plan.tour.empty());
    CHECK(plan.guard_bound.lower == 0);
    CHECK(plan.audit.samples == 0);
  }
}
