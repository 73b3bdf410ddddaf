// Plans in reachable free space, with answers known by construction: sealed and open rooms,
// interpenetrating and open shells (checked with an independent winding number), a flight band
// above a panel field, and a guard only the voxel graph can connect.
#include <catch2/catch.hpp>

#include "core/geometry/ray_caster.hpp"
#include "core/guards/hand_back.hpp"
#include "core/planner.hpp"
#include "core/route/roadmap.hpp"
#include "tests/scenes.hpp"
#include "tests/setup.hpp"
#include "tests/winding_number.hpp"

using namespace sightline;

namespace {

// Every plan: no path segment crosses a triangle or leaves the workspace, the clearance holds
// at samples every clearance / 4 along it, every guard is on the path (reached), and no guard
// sits inside a solid (winding number <= 0.5).
void check_reachable_plan(const Mesh& mesh, const Plan& plan) {
  const RayCaster rc(mesh);
  for (std::size_t i = 0; i + 1 < plan.path.size(); ++i) {
    const Vec3 a = plan.path[i], b = plan.path[i + 1];
    REQUIRE_FALSE(rc.occluded(a, b));
    REQUIRE(plan.workspace.contains(a));
    if (plan.clearance > 0) {
      const int steps = std::max(1, static_cast<int>((b - a).norm() / (plan.clearance / 4)));
      for (int s = 0; s <= steps; ++s) {
        const Vec3 p = a + (b - a) * (static_cast<double>(s) / steps);
        REQUIRE(rc.distance_to_surface(p) >= plan.clearance * (1 - 1e-6));
      }
    }
  }
  std::vector<std::uint8_t> on_path(plan.guards.guards.size(), 0);
  for (auto g : plan.path_guard)
    if (g >= 0) on_path[static_cast<std::size_t>(g)] = 1;
  for (std::size_t g = 0; g < plan.guards.guards.size(); ++g) {
    INFO("guard " << g << " at " << plan.guards.guards[g].position.transpose());
    CHECK(on_path[g]);
    CHECK(test::winding_number(mesh, plan.guards.guards[g].position) <= 0.5);
  }
  CHECK(plan.unreachable_guards.empty());
}

double object_area(const Mesh& mesh, std::uint32_t object) {
  double a = 0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    if (mesh.object_ids[t] == object) a += mesh.areas[t];
  return a;
}

// Area of the patches of one object that the plan covers.
double covered_area_of(const Mesh& mesh, const Plan& plan, std::uint32_t object) {
  double a = 0;
  for (std::size_t i = 0; i < plan.patches.count(); ++i) {
    const auto& p = plan.patches.patches[i];
    if (mesh.object_ids[p.triangle] == object && plan.guards.covered[i]) a += p.area;
  }
  return a;
}

// A 1 m room whose walls face inwards, with a square hole of side w in its +x wall and a cube
// floating inside (object 1), and a cube outside (object 2).
Mesh room_scene(double w) {
  RawMesh room = test::box_with_hole_raw(Vec3::Zero(), Vec3::Ones(), w);
  for (auto& t : room.triangles) std::swap(t[1], t[2]);
  test::append(room, test::box_raw({0.4, 0.4, 0.3}, {0.6, 0.6, 0.5}));
  test::append(room, test::box_raw({1.3, 0.3, 0}, {1.6, 0.6, 0.3}));
  return build_mesh(room);
}

}  // namespace

TEST_CASE("winding number helper: 1 inside a closed box, 0 outside, 2 in an overlap",
          "[reachable]") {
  RawMesh raw = test::box_raw(Vec3::Zero(), Vec3::Ones());
  const Mesh one = build_mesh(raw);
  CHECK(test::winding_number(one, Vec3::Constant(0.5)) == Approx(1.0));
  CHECK(std::abs(test::winding_number(one, Vec3::Constant(1.5))) < 1e-9);
  test::append(raw, test::box_raw(Vec3::Constant(0.5), Vec3::Constant(1.5)));
  CHECK(test::winding_number(build_mesh(raw), Vec3::Constant(0.75)) == Approx(2.0));
}

// The room scenes' plan options: range 1 m, 0.1 m patches, a workspace around the room.
PlanOptions room_options(double clearance) {
  PlanOptions o;
  o.sensor.max_range = 1.0;
  o.patches.patch_size = 0.1;
  o.free_space.clearance = clearance;
  o.free_space.workspace = Aabb{Vec3(-0.2, -0.2, -0.2), Vec3(1.8, 1.2, 1.2)};
  return o;
}

TEST_CASE("a room with a 1 mm hole and clearance 5 mm: no guard inside, its inside unreachable",
          "[reachable][planner]") {
  const Mesh mesh = room_scene(0.001);
  PlanOptions o = room_options(0.005);
  o.free_space.voxel_size = 0.005;
  const Plan plan = plan_inspection(mesh, o);
  CHECK(plan.free_space.voxel_size == Approx(0.005));
  for (const auto& g : plan.guards.guards) {
    CHECK_FALSE(((g.position.array() > 0.0).all() && (g.position.array() < 1.0).all()));
  }
  // The room's walls face in, away from the robot outside: they are flipped to face it
  // (core/free_space/facing.hpp) and inspected from outside. The inner cube is unreachable, but
  // for the odd patch a guard outside sees through the 1 mm hole (a sight line may pass where a
  // robot cannot; each patch is at most 0.1 x 0.1); the outside cube is seen.
  REQUIRE(plan.warnings.size() == 1);
  CHECK(plan.warnings[0].find("1 object") != std::string::npos);
  CHECK(plan.guards.unreachable_measure >= object_area(mesh, 1) - 0.05);
  CHECK(covered_area_of(mesh, plan, 0) >= 0.9 * object_area(mesh, 0));
  CHECK(covered_area_of(mesh, plan, 2) >= 0.95 * object_area(mesh, 2));
  check_reachable_plan(mesh, plan);
}

TEST_CASE("a doorway wider than twice the clearance and a start inside: the inside is inspected",
          "[reachable][planner]") {
  const Mesh mesh = room_scene(0.2);
  PlanOptions o = room_options(0.02);
  o.route.start = Vec3(0.2, 0.5, 0.5);
  // All of the reachable surface: with 0.99 the 1% left over may all fall on the small inner
  // cube (the merge step spends that slack where it saves a guard).
  o.guards.coverage_target = 1.0;
  const Plan plan = plan_inspection(mesh, o);
  CHECK(covered_area_of(mesh, plan, 0) >= 0.9 * object_area(mesh, 0));  // the room's walls
  CHECK(covered_area_of(mesh, plan, 1) >= 0.9 * object_area(mesh, 1));  // the inner cube
  CHECK(plan.start == *o.route.start);
  check_reachable_plan(mesh, plan);
}

TEST_CASE("a body with a gap wider than the robot: from outside no guard enters, with "
          "enter_enclosed the inside is inspected",
          "[reachable][planner]") {
  // An outward-facing 1 m box with a 0.3 m opening (one open object) and a cube inside it.
  RawMesh raw = test::box_with_hole_raw(Vec3::Zero(), Vec3::Ones(), 0.3);
  test::append(raw, test::box_raw({0.3, 0.3, 0.2}, {0.6, 0.6, 0.5}));
  const Mesh mesh = build_mesh(raw);
  PlanOptions o = room_options(0.02);
  const Plan plan = plan_inspection(mesh, o);
  CHECK(plan.free_space.enclosed_voxels > 0);
  for (const auto& g : plan.guards.guards) {
    CHECK_FALSE(((g.position.array() > 0.0).all() && (g.position.array() < 1.0).all()));
  }
  CHECK(covered_area_of(mesh, plan, 1) < 0.5 * object_area(mesh, 1));  // seen only through the gap
  check_reachable_plan(mesh, plan);
  o.free_space.enter_enclosed = true;
  o.guards.coverage_target = 0.99;
  const Plan in = plan_inspection(mesh, o);
  CHECK(in.free_space.enclosed_voxels == 0);
  CHECK(covered_area_of(mesh, in, 1) >= 0.9 * object_area(mesh, 1));
  CHECK(in.unreachable_guards.empty());
}

TEST_CASE("interpenetrating closed shells and an open box: no guard inside a solid",
          "[reachable][planner]") {
  PlanOptions o;
  o.sensor.max_range = 1.5;
  o.patches.patch_size = 0.1;
  SECTION("two interpenetrating boxes (the faces of each inside the other are unreachable)") {
    RawMesh raw = test::box_raw(Vec3::Zero(), Vec3::Ones());
    test::append(raw, test::box_raw({0.5, 0.3, 0.3}, {1.5, 0.7, 0.7}));
    const Mesh mesh = build_mesh(raw);
    const Plan plan = plan_inspection(mesh, o);
    REQUIRE(plan.guards.guards.size() > 3);
    // Inside faces: box 2's faces at x in (0.5, 1) and box 1's +x face inside box 2.
    CHECK(plan.guards.unreachable_measure > 0.4 * 0.4 * 2 + 4 * 0.5 * 0.4 - 0.05);
    CHECK(plan.guards.fraction_of_reachable() >= 0.99);
    check_reachable_plan(mesh, plan);
  }
  SECTION("a box with its top face missing") {
    RawMesh raw = test::box_raw(Vec3::Zero(), Vec3::Ones());
    raw.triangles.erase(raw.triangles.begin() + 2, raw.triangles.begin() + 4);  // +z face
    raw.object_ids.resize(raw.triangles.size());
    const Mesh mesh = build_mesh(raw);
    REQUIRE_FALSE(mesh.closed);
    const Plan plan = plan_inspection(mesh, o);
    REQUIRE(plan.guards.guards.size() > 3);
    check_reachable_plan(mesh, plan);
  }
}

TEST_CASE("a flight band 3-6 m above a tilted panel field covers it", "[reachable][planner]") {
  // 4 x 3 panels of 2 m x 1 m, tilted 25 degrees about x, their top sides facing up and south.
  RawMesh raw;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double x0 = 3.0 * i, y0 = 2.5 * j;
      const double c = std::cos(deg_to_rad(25)), s = std::sin(deg_to_rad(25));
      const auto base = static_cast<std::uint32_t>(raw.vertices.size());
      raw.vertices.push_back({x0, y0, 0.5});
      raw.vertices.push_back({x0 + 2, y0, 0.5});
      raw.vertices.push_back({x0 + 2, y0 + c, 0.5 + s});
      raw.vertices.push_back({x0, y0 + c, 0.5 + s});
      raw.triangles.push_back({base, base + 1, base + 2});
      raw.triangles.push_back({base, base + 2, base + 3});
    }
  }
  const Mesh mesh = build_mesh(raw);
  PlanOptions o;
  o.sensor.max_range = 8.0;
  o.sensor.max_incidence_deg = 60;
  o.patches.patch_size = 0.25;
  o.free_space.workspace = Aabb{Vec3(-2, -2, 3), Vec3(13, 9, 6)};  // the field lies below the box
  const Plan plan = plan_inspection(mesh, o);
  CHECK(plan.guards.fraction() >= 0.95);
  for (const auto& g : plan.guards.guards) {
    CHECK(g.position.z() >= 3.0);
    CHECK(g.position.z() <= 6.0);
  }
  check_reachable_plan(mesh, plan);
}

TEST_CASE("a guard the sampled roadmap misses is joined through the voxel graph",
          "[reachable][roadmap]") {
  // A closed room with a 0.2 m doorway; the guard inside, the start outside. Without samples
  // (node budget 2) the direct edge is blocked by the wall, so only the voxel graph connects.
  const Mesh mesh = room_scene(0.2);
  const RayCaster rc(mesh);
  const Aabb ws{Vec3(-0.2, -0.2, -0.2), Vec3(1.8, 1.2, 1.2)};
  ReachableOptions ro;
  ro.block_enclosed = false;  // from outside, the room is entered only with the rule off
  const ReachableSpace reach(mesh, ws, 0.02, ro);
  const FreeSpace space(rc, mesh, ws, 0.02, &reach);
  const Vec3 guard(0.2, 0.8, 0.7), start(1.7, 1.1, 1.1);
  REQUIRE(space.is_free(guard));
  REQUIRE(space.is_free(start));
  RoadmapOptions o;
  o.max_nodes = 2;
  o.voxel_links = false;
  const std::vector<Vec3> guards{guard};
  CHECK(build_roadmap(space, guards, start, o).unreachable_guards.size() == 1);
  o.voxel_links = true;
  const Roadmap map = build_roadmap(space, guards, start, o);
  CHECK(map.unreachable_guards.empty());
  CHECK(map.stats.voxel_links == 1);
  for (const auto& e : map.edges) {
    const Vec3 a = map.nodes[e.a], b = map.nodes[e.b];
    REQUIRE_FALSE(rc.occluded(a, b));
    const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.005));
    for (int s = 0; s <= steps; ++s) {
      REQUIRE(rc.distance_to_surface(a + (b - a) * (static_cast<double>(s) / steps)) >= 0.02);
    }
  }
}

TEST_CASE("a dropped guard gives its surface back: other candidates cover it where allowed",
          "[reachable][guards]") {
  // A 1 m cube; the guards on its -x side are dropped as if no path reached them.
  SensorConstraints s;
  s.max_range = 4.0;
  s.max_incidence_deg = 80.0;
  test::Setup t(test::box_raw(Vec3::Zero(), Vec3::Ones()), s, 0.25, 3.0, 0.05);
  GuardOptions go;
  go.seed = 3;
  GuardResult r = select_guards(t.kernel, t.space, go);
  const double full = r.covered_measure;
  std::vector<std::uint32_t> dropped;
  for (std::uint32_t g = 0; g < r.guards.size(); ++g)
    if (r.guards[g].position.x() < 0.0) dropped.push_back(g);
  REQUIRE_FALSE(dropped.empty());  // the -x face is seen only from x < 0
  auto x_face_covered = [&](const GuardResult& res) {
    double a = 0;
    for (std::size_t i = 0; i < t.patches.count(); ++i)
      if (res.covered[i] && t.patches.patches[i].centre.x() < 1e-9) a += t.patches.patches[i].area;
    return a;
  };
  SECTION("reachable candidates see it (x > -0.5): coverage comes back") {
    std::vector<Guard> removed;
    const auto accept = [](const Vec3& p) { return p.x() > -0.5; };
    const std::size_t added =
        hand_back_surface(t.kernel, t.space, go, {}, dropped, accept, r, removed);
    CHECK(added > 0);
    CHECK(removed.size() == dropped.size());
    CHECK(r.covered_measure >= 0.98 * full);
    CHECK(x_face_covered(r) >= 0.95);
    for (const auto& g : r.guards) CHECK(g.position.x() > -0.5);
  }
  SECTION("no allowed candidate sees the -x face (x >= 0.01): exactly it becomes unreachable") {
    std::vector<Guard> removed;
    const auto accept = [](const Vec3& p) { return p.x() >= 0.01; };
    hand_back_surface(t.kernel, t.space, go, {}, dropped, accept, r, removed);
    CHECK(x_face_covered(r) == 0.0);
    CHECK(r.unreachable_measure == Approx(1.0).margin(1e-9));
    CHECK(r.covered_measure >= 0.98 * (full - 1.0));
  }
}

TEST_CASE("joins_start: a point in straight free sight of the start's component joins it",
          "[reachable][roadmap]") {
  const Mesh mesh = build_mesh(test::box_raw(Vec3::Zero(), Vec3::Ones()));
  const RayCaster rc(mesh);
  const FreeSpace space(rc, mesh, mesh.bbox.grown(3.0), 0.05);
  RoadmapOptions o;
  o.max_nodes = 1;  // the start alone
  const Roadmap map = build_roadmap(space, {}, Vec3(3.5, 0.5, 0.5), o);
  CHECK(joins_start(space, map, Vec3(2.0, 3.0, 0.5)));
  CHECK_FALSE(joins_start(space, map, Vec3(-1.0, 0.5, 0.5)));  // behind the cube
  CHECK_FALSE(joins_start(space, map, Vec3(0.5, 0.5, 0.5)));   // inside it
}

TEST_CASE("a time limit that has run out before the free space is built: status time_limit, "
          "no guard, nothing claimed",
          "[reachable][planner]") {
  const Mesh mesh = build_mesh(test::box_raw(Vec3::Zero(), Vec3::Ones()));
  PlanOptions o;
  o.sensor.max_range = 3.0;
  o.patches.patch_size = 0.25;
  // Below a clock tick: the deadline is the run's start, so the free-space stage stops at its
  // first check on any machine.
  o.stop.time_limit_s = 1e-12;
  const Plan plan = plan_inspection(mesh, o);
  CHECK(plan.free_space.timed_out);
  CHECK(plan.guards.status == CoverageStatus::TimeLimit);
  CHECK(plan.guards.guards.empty());
  CHECK(plan.unreachable_guards.empty());
  CHECK(plan.path.empty());
  CHECK(plan.guards.covered_measure == 0.0);
  CHECK(plan.guards.unreachable_measure == 0.0);  // not known to be unreachable either
  CHECK(plan.guards.total_measure == Approx(6.0));
  CHECK(plan.guards.covered.size() == plan.patches.count());
  CHECK(plan.free_space.reachable_voxels == 0);
  REQUIRE_FALSE(plan.warnings.empty());
  // Core names the setting by its key; the command line spells it (--time-limit).
  CHECK(plan.warnings.back().find("{time_limit}") != std::string::npos);
  // The same plan without the limit covers the cube.
  o.stop.time_limit_s = std::numeric_limits<double>::infinity();
  const Plan full = plan_inspection(mesh, o);
  CHECK_FALSE(full.free_space.timed_out);
  CHECK(full.guards.status == CoverageStatus::Complete);
  CHECK_FALSE(full.guards.guards.empty());
}

TEST_CASE("a wall across the workspace: guards behind it are dropped, handed back and their "
          "surface counted unreachable",
          "[reachable][planner]") {
  // A 3 m plate at x = 0 wider than the workspace, a cube on each side. The flood from the
  // workspace boundary fills both halves, but the path starts on the -x side (nearest the
  // model's min corner): the guards that see the +x cube are in free space no path reaches.
  RawMesh raw = test::plane_raw(1.5);
  for (auto& v : raw.vertices) v = Vec3(v.z(), v.x(), v.y());  // into the plane x = 0
  test::append(raw, test::box_raw({-0.8, -0.15, -0.15}, {-0.5, 0.15, 0.15}));
  test::append(raw, test::box_raw({0.5, -0.15, -0.15}, {0.8, 0.15, 0.15}));
  const Mesh mesh = build_mesh(raw);
  PlanOptions o;
  o.sensor.max_range = 3.0;
  o.patches.patch_size = 0.25;
  o.free_space.workspace = Aabb{Vec3(-1.2, -1, -1), Vec3(1.2, 1, 1)};
  const Plan plan = plan_inspection(mesh, o);
  REQUIRE(plan.start.x() < 0.0);
  REQUIRE_FALSE(plan.unreachable_guards.empty());
  for (const auto& g : plan.unreachable_guards) CHECK(g.position.x() > 0.0);
  for (const auto& g : plan.guards.guards) CHECK(g.position.x() < 0.0);
  for (const auto& p : plan.path) CHECK(p.x() < 0.0);
  // The +x cube was handed back, found no candidate a path reaches, and is unreachable: none
  // of it covered, all of it in the unreachable area. The -x cube is inspected.
  CHECK(covered_area_of(mesh, plan, 2) == 0.0);
  CHECK(plan.guards.unreachable_measure >= object_area(mesh, 2) * (1 - 1e-9));
  CHECK(covered_area_of(mesh, plan, 1) >= 0.95 * object_area(mesh, 1));
  CHECK(plan.guards.status == CoverageStatus::Partial);
  CHECK(plan.guards.guards.size() + plan.unreachable_guards.size() >= 2);
}
