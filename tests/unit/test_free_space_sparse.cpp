// Free space at the robot's own resolution (core/free_space/sparse_grid.hpp): openings just
// wider than twice the clearance pass and just narrower seal in workspaces far too large for a
// dense grid at that resolution; a hollow box entered through a door is inspected inside; every
// guard, roadmap node and path point keeps the clearance (brute force over all triangles); the
// plan does not depend on the thread count.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/free_space/free_space.hpp"
#include "core/free_space/reachable_space.hpp"
#include "core/free_space/sparse_grid.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/planner.hpp"
#include "core/route/roadmap.hpp"
#include "tests/scenes.hpp"

using namespace sightline;

namespace {

double distance_to_mesh(const Mesh& mesh, const Vec3& p) {
  double d2 = kInf;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    d2 = std::min(
        d2, point_triangle_distance2(p, mesh.corner(t, 0), mesh.corner(t, 1), mesh.corner(t, 2)));
  return std::sqrt(d2);
}

// A closed hollow box: outer cube [0, s]^3 facing out, inner cube [t, s - t]^3 facing in (into
// the cavity), joined by a square tunnel of side door through the +x wall.
RawMesh hollow_box_with_door(double s, double t, double door) {
  RawMesh raw = test::box_with_hole_raw(Vec3::Zero(), Vec3::Constant(s), door);
  RawMesh inner = test::box_with_hole_raw(Vec3::Constant(t), Vec3::Constant(s - t), door);
  for (auto& tri : inner.triangles) std::swap(tri[1], tri[2]);
  inner.object_names = {"cavity"};
  test::append(raw, inner);
  const double c = 0.5 * s, y0 = c - door / 2, y1 = c + door / 2;
  RawMesh tunnel;
  tunnel.object_names = {"door"};
  // Four quads from x = s - t to x = s, facing into the tunnel.
  auto quad = [&](const Vec3& a, const Vec3& b, const Vec3& cc, const Vec3& d) {
    const auto base = static_cast<std::uint32_t>(tunnel.vertices.size());
    tunnel.vertices.insert(tunnel.vertices.end(), {a, b, cc, d});
    tunnel.triangles.push_back({base, base + 1, base + 2});
    tunnel.triangles.push_back({base, base + 2, base + 3});
  };
  const double x0 = s - t, x1 = s;
  quad({x0, y0, y0}, {x1, y0, y0}, {x1, y1, y0}, {x0, y1, y0});  // floor, facing +z
  quad({x0, y1, y1}, {x1, y1, y1}, {x1, y0, y1}, {x0, y0, y1});  // ceiling, facing -z
  quad({x0, y0, y1}, {x1, y0, y1}, {x1, y0, y0}, {x0, y0, y0});  // wall y0, facing +y
  quad({x0, y1, y0}, {x1, y1, y0}, {x1, y1, y1}, {x0, y1, y1});  // wall y1, facing -y
  tunnel.object_ids.assign(tunnel.triangles.size(), 0);
  test::append(raw, tunnel);
  return raw;
}

}  // namespace

TEST_CASE("openings wider than 2c + tolerance pass, narrower than 2c seal, in a 100 m workspace",
          "[free_space][sparse]") {
  // A 1 m box with a square hole of side w in its +x face; the robot starts inside (so the
  // enclosed-space rule is off) and gets out exactly when the hole lets it through. At c = 5 cm
  // a dense grid of c-sized voxels over this workspace would need 8e9 voxels.
  const double c = 0.05;
  const Aabb ws{Vec3::Constant(-50.0), Vec3::Constant(50.0)};
  const Vec3 inside(0.5, 0.5, 0.5), outside(1.5, 0.5, 0.5);
  ReachableOptions o;
  o.start = inside;
  auto gets_out = [&](double w, ReachableStats* stats = nullptr) {
    const Mesh mesh = build_mesh(test::box_with_hole_raw(Vec3::Zero(), Vec3::Ones(), w));
    const ReachableSpace space(mesh, ws, c, o);
    if (stats) *stats = space.stats();
    CHECK(space.warning().empty());
    return space.contains(outside);
  };
  ReachableStats stats;
  REQUIRE_FALSE(gets_out(2 * c * 0.99, &stats));
  CHECK(stats.voxel_size == Approx(c / 2).epsilon(1e-6));
  CHECK(stats.voxels > 5'000'000'000ull);
  CHECK(stats.active_voxels < 20'000'000);
  CHECK(stats.memory_bytes < 200'000'000);
  // The stated resolution: 2 (c + dip) + sqrt(3) voxels, about 2.93 c.
  CHECK(stats.resolution == Approx(2 * stats.free_distance + std::sqrt(3.0) * stats.voxel_size));
  CHECK(stats.resolution > 2 * c);
  CHECK(stats.resolution < 3.0 * c);
  // An axis-aligned square hole passes once its side exceeds 2 (c + dip) + one voxel (2.56 c):
  // then a row of voxel centres through it is free wherever the grid falls.
  for (double delta : {0.6, 0.8, 1.0}) {
    INFO("pass at 2c + " << delta << " c");
    CHECK(gets_out(2 * c + delta * c));
  }
  for (double delta : {0.01, 0.1, 0.5}) {
    INFO("seal at 2c - " << delta << " c");
    CHECK_FALSE(gets_out(2 * c - delta * c));
  }
}

TEST_CASE("a hollow box entered through a door just wider than the robot is inspected inside",
          "[free_space][sparse][planner]") {
  // 10 m box, walls 0.2 m, a 0.6 m door, clearance 0.2, workspace 90 m on a side: the dense
  // grid coarsened its voxels to 0.42 m and sealed the door (0.66 of the box seen).
  const Mesh mesh = build_mesh(hollow_box_with_door(10.0, 0.2, 0.6));
  PlanOptions o;
  o.free_space.clearance = 0.2;
  o.patches.patch_size = 1.0;
  o.free_space.enter_enclosed = true;
  o.free_space.workspace = Aabb{Vec3::Constant(-40.0), Vec3::Constant(50.0)};
  o.report.audit_samples = 0;
  const Plan plan = plan_inspection(mesh, o);
  CHECK(plan.free_space.voxel_size == Approx(0.1).epsilon(1e-3));
  for (const auto& w : plan.warnings) CHECK(w.find("free space") == std::string::npos);
  double inside = 0.0, seen = 0.0;
  for (std::size_t i = 0; i < plan.patches.count(); ++i) {
    const Patch& p = plan.patches.patches[i];
    if (mesh.object_names[mesh.object_ids[p.triangle]] != "cavity") continue;
    inside += p.area;
    if (plan.guards.covered[i]) seen += p.area;
  }
  REQUIRE(inside > 500.0);
  CHECK(seen / inside >= 0.97);
  // Some guard is inside the cavity and the path reaches it.
  bool guard_inside = false;
  for (const auto& g : plan.guards.guards)
    guard_inside =
        guard_inside || ((g.position.array() > 0.2).all() && (g.position.array() < 9.8).all());
  CHECK(guard_inside);
  CHECK(plan.unreachable_guards.empty());
}

TEST_CASE("every guard, roadmap node and path point keeps the clearance (brute force)",
          "[free_space][sparse][roadmap]") {
  // Three boxes and a box with a doorway: narrow places for guards and paths.
  RawMesh raw = test::three_boxes_raw();
  test::append(raw, test::box_with_hole_raw(Vec3(0, 2.5, 0), Vec3(1.2, 3.7, 1.2), 0.5));
  const Mesh mesh = build_mesh(raw);
  PlanOptions o;
  o.sensor.max_range = 2.0;
  o.patches.patch_size = 0.2;
  o.free_space.clearance = 0.08;
  o.free_space.enter_enclosed = true;
  o.report.audit_samples = 0;
  // Segments are checked exactly up to the ray caster's float round-off.
  const double tol = 1e-5 * mesh.bbox.diagonal();
  auto check_plan = [&](const Plan& plan) {
    REQUIRE_FALSE(plan.guards.guards.empty());
    for (const auto& g : plan.guards.guards)
      REQUIRE(distance_to_mesh(mesh, g.position) >= o.free_space.clearance - tol);
    REQUIRE(plan.path.size() >= 2);
    for (std::size_t i = 0; i + 1 < plan.path.size(); ++i) {
      const Vec3 a = plan.path[i], b = plan.path[i + 1];
      const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.01));
      for (int k = 0; k <= steps; ++k) {
        const Vec3 p = a + (b - a) * (static_cast<double>(k) / steps);
        INFO("path segment " << i << " at " << p.transpose());
        REQUIRE(distance_to_mesh(mesh, p) >= o.free_space.clearance - tol);
      }
    }
  };
  const Plan one = [&] {
    PlanOptions t = o;
    t.threads = 1;
    return plan_inspection(mesh, t);
  }();
  check_plan(one);
  SECTION("the roadmap's nodes, voxel links included") {
    const RayCaster caster(mesh);
    ReachableOptions ro;
    ro.block_enclosed = false;
    const ReachableSpace reach(mesh, one.workspace, o.free_space.clearance, ro);
    const FreeSpace space(caster, mesh, one.workspace, o.free_space.clearance, &reach);
    std::vector<Vec3> guards;
    for (const auto& g : one.guards.guards) guards.push_back(g.position);
    RoadmapOptions rm;
    rm.initial_samples = 20;  // few samples: most guards join through the voxel graph
    rm.max_stalled_rounds = 1;
    rm.batch = 10;
    const Roadmap map = build_roadmap(space, guards, *reach.start(), rm);
    CHECK(map.unreachable_guards.empty());
    for (const Vec3& p : map.nodes)
      REQUIRE(distance_to_mesh(mesh, p) >= o.free_space.clearance - tol);
    for (const auto& e : map.edges) {
      const Vec3 a = map.nodes[e.a], b = map.nodes[e.b];
      const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.005));
      for (int k = 0; k <= steps; ++k)
        REQUIRE(distance_to_mesh(mesh, a + (b - a) * (static_cast<double>(k) / steps)) >=
                o.free_space.clearance - tol);
    }
  }
  SECTION("the same plan on two threads") {
    PlanOptions t = o;
    t.threads = 2;
    const Plan two = plan_inspection(mesh, t);
    REQUIRE(two.guards.guards.size() == one.guards.guards.size());
    for (std::size_t g = 0; g < one.guards.guards.size(); ++g)
      CHECK(two.guards.guards[g].position == one.guards.guards[g].position);
    CHECK(two.path == one.path);
    CHECK(two.free_space.reachable_voxels == one.free_space.reachable_voxels);
    CHECK(two.free_space.active_voxels == one.free_space.active_voxels);
  }
}
