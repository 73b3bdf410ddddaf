// Shared patches: small neighbouring triangles grouped into one patch (patch_groups.hpp).
#include <catch2/catch.hpp>
#include <cmath>

#include "core/geometry/patch_groups.hpp"
#include "core/geometry/patches.hpp"
#include "core/parallel.hpp"
#include "core/planner.hpp"
#include "render/plan_picture.hpp"
#include "tests/scenes.hpp"

using namespace sightline;

namespace {

// The cube [0, 1]^3 with each face an n x n grid of quads (two triangles each), outwards.
RawMesh fine_cube_raw(int n) {
  RawMesh raw;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      RawMesh face = test::plane_raw(0.5, 0.0, n);  // facing +z, [-0.5, 0.5]^2
      for (auto& v : face.vertices) {
        Vec3 p(v.x() + 0.5, v.y() + 0.5, side ? 1.0 : 0.0);
        if (!side) p.x() = 1.0 - p.x();  // mirrored: the bottom faces -z
        // Rotate the z axis onto `axis` (a cyclic permutation keeps handedness).
        v = axis == 2 ? p : axis == 0 ? Vec3(p.z(), p.x(), p.y()) : Vec3(p.y(), p.z(), p.x());
        // Snapped to the grid, so the faces' edge vertices weld bit for bit.
        for (int k = 0; k < 3; ++k) v[k] = std::round(v[k] * n) / n;
      }
      face.object_names.clear();
      test::append(raw, face);
    }
  raw.object_ids.assign(raw.triangles.size(), 0);
  raw.object_names = {"cube"};
  return raw;
}

// Edge-connected: a breadth-first walk over shared edges from the first member reaches all.
bool edge_connected(const Mesh& mesh, std::span<const std::uint32_t> members) {
  std::vector<std::uint8_t> reached(members.size(), 0);
  std::vector<std::size_t> queue{0};
  reached[0] = 1;
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const Triangle& a = mesh.triangles[members[queue[q]]];
    for (std::size_t j = 0; j < members.size(); ++j) {
      if (reached[j]) continue;
      const Triangle& b = mesh.triangles[members[j]];
      int shared = 0;
      for (auto u : a)
        for (auto w : b) shared += u == w;
      if (shared >= 2) reached[j] = 1, queue.push_back(j);
    }
  }
  return queue.size() == members.size();
}

// Every property a shared patch promises, checked patch by patch.
void check_patches(const Mesh& mesh, const PatchSet& set) {
  const double s = set.patch_size;
  CHECK(set.total_area == Approx(mesh.surface_area).epsilon(1e-12));
  // Each triangle is covered whole by one patch or split into pieces of its own.
  std::vector<double> covered(mesh.triangle_count(), 0.0);
  std::vector<std::size_t> whole(mesh.triangle_count(), 0);
  for (std::size_t i = 0; i < set.count(); ++i) {
    const Patch& p = set.patches[i];
    const auto members = set.triangles_of(i);
    REQUIRE(!members.empty());
    CHECK(members[0] == p.triangle);
    if (members.size() == 1) {
      covered[p.triangle] += p.area;
      continue;
    }
    INFO("patch " << i << " of " << members.size() << " triangles");
    double area = 0.0;
    for (auto t : members) {
      area += mesh.areas[t], covered[t] += mesh.areas[t], ++whole[t];
      CHECK(mesh.object_ids[t] == mesh.object_ids[p.triangle]);
      CHECK(mesh.normals[t].dot(p.normal) >= std::cos(deg_to_rad(2 * kGroupNormalDeg)) - 1e-12);
      // Within s of the seed's centroid, so within 2 s of the representative's.
      for (int k = 0; k < 3; ++k)
        CHECK((mesh.corner(t, k) - p.centre).norm() <= 2 * s * (1 + 1e-12));
    }
    CHECK(p.area == Approx(area).epsilon(1e-14));
    CHECK(p.area <= s * s * (1 + 1e-12));
    CHECK(p.piece == 0u);
    CHECK(p.normal == mesh.normals[p.triangle]);
    CHECK((p.centre -
           (mesh.corner(p.triangle, 0) + mesh.corner(p.triangle, 1) + mesh.corner(p.triangle, 2)) /
               3.0)
              .norm() < 1e-12);
    CHECK(edge_connected(mesh, members));
    CHECK(patch_surface(mesh, set, i).size() == members.size());
  }
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    CHECK(whole[t] <= 1u);
    CHECK(covered[t] == Approx(mesh.areas[t]).epsilon(1e-12));
  }
}

}  // namespace

TEST_CASE("shared patches: a fine flat grid gets about area / s^2 patches", "[patches]") {
  // 2 m x 2 m in 200 x 200 quads: 80,000 right triangles of legs 1 cm. At s = 0.1 no triangle
  // is split; one patch per triangle was 80,000, area / s^2 is 400.
  const Mesh grid = build_mesh(test::plane_raw(1.0, 0.0, 200));
  const double s = 0.1;
  const PatchSet set = make_patches(grid, s);
  check_patches(grid, set);
  // Grouping only lowers the count, so the header's bound holds.
  CHECK(set.count() <= 2 * 400 + grid.triangle_count());
  // No patch is above s^2, so at least area / s^2. A group stops at area s^2 or at its seed's
  // ball of radius s (a disc of area pi s^2 on a plane): on a plane the area stops it first
  // unless earlier groups hem it in. The algorithm is deterministic; on this grid it makes
  // 478 patches (1.2 area / s^2), asserted with room: <= 1.5 area / s^2.
  CHECK(set.count() >= 400);
  CHECK(set.count() <= 600);
  // At a size that splits every triangle nothing is grouped.
  const PatchSet tiny = make_patches(grid, 0.005);
  for (std::size_t i = 0; i < tiny.count(); ++i) CHECK(!tiny.shared(i));
}

TEST_CASE("shared patches: no group crosses a crease or an object boundary", "[patches]") {
  // A fine cube: every member of a patch has its patch's normal exactly (faces meet at 90
  // degrees, far above the grouping angle).
  const Mesh cube = build_mesh(fine_cube_raw(30));
  REQUIRE(cube.closed);
  const PatchSet set = make_patches(cube, 0.2);
  check_patches(cube, set);
  std::size_t shared = 0;
  for (std::size_t i = 0; i < set.count(); ++i) {
    shared += set.shared(i);
    for (auto t : set.triangles_of(i)) CHECK(cube.normals[t] == set.patches[i].normal);
  }
  CHECK(shared > 0);
  CHECK(set.count() < cube.triangle_count() / 10);
  // Two coplanar grids welded along x = 0, as two objects: no patch takes triangles of both.
  RawMesh two = test::plane_raw(0.5, 0.0, 20);
  for (auto& v : two.vertices) v.x() -= 0.5;
  RawMesh right = test::plane_raw(0.5, 0.0, 20);
  for (auto& v : right.vertices) v.x() += 0.5;
  test::append(two, right);
  const Mesh pair = build_mesh(two);
  REQUIRE(pair.vertices_welded > 0);
  const PatchSet ps = make_patches(pair, 0.3);
  check_patches(pair, ps);
  // The same grids as one object do share patches across the seam (so the test above means
  // something): some patch has members on both sides.
  RawMesh one = two;
  one.object_ids.assign(one.triangles.size(), 0);
  one.object_names = {"one"};
  const Mesh joined = build_mesh(one);
  const PatchSet js = make_patches(joined, 0.3);
  check_patches(joined, js);
  bool across = false;
  for (std::size_t i = 0; i < js.count(); ++i) {
    bool left = false, rightside = false;
    for (auto t : js.triangles_of(i)) {
      const double x = (joined.corner(t, 0) + joined.corner(t, 1) + joined.corner(t, 2)).x() / 3;
      (x < 0 ? left : rightside) = true;
    }
    across = across || (left && rightside);
  }
  CHECK(across);
}

TEST_CASE("shared patches: a fine sphere groups within the normal angle, same on any thread count",
          "[patches]") {
  const Mesh sphere = build_mesh(test::sphere_raw({0, 0, 0}, 1.0, 60, 120));
  std::vector<PatchSet> sets;
  for (std::size_t threads : {1, 2}) {
    const ThreadLimit limit(threads);
    sets.push_back(make_patches(sphere, 0.3));
  }
  check_patches(sphere, sets[0]);
  REQUIRE(sets[0].count() == sets[1].count());
  CHECK(sets[0].members == sets[1].members);
  CHECK(sets[0].member_first == sets[1].member_first);
  for (std::size_t i = 0; i < sets[0].count(); ++i) {
    CHECK(sets[0].patches[i].centre == sets[1].patches[i].centre);
    CHECK(sets[0].patches[i].area == sets[1].patches[i].area);
  }
  CHECK(sets[0].count() < sphere.triangle_count() / 4);
}

TEST_CASE("shared patches: the audit of a plan on fine meshes agrees with the planner",
          "[patches][audit]") {
  // A fine sphere above a fine floor (two objects): the floor under the sphere is seen only
  // at a slant, so the plan's coverage is a real area figure of shared patches.
  RawMesh raw = test::plane_raw(2.0, 0.0, 80);
  test::append(raw, test::sphere_raw({0, 0, 1.2}, 1.0, 48, 96));
  const Mesh mesh = build_mesh(raw);
  PlanOptions po;
  po.sensor.max_range = 3.0;
  po.sensor.max_incidence_deg = 60.0;
  po.free_space.margin = 1.0;
  po.patches.patch_size = 0.1;
  po.route.connect = false;
  po.report.audit_samples = 40'000;
  const Plan plan = plan_inspection(mesh, po);
  std::size_t shared = 0;
  for (std::size_t i = 0; i < plan.patches.count(); ++i) shared += plan.patches.shared(i);
  CHECK(shared > plan.patches.count() / 2);
  REQUIRE(plan.audit.samples == 40'000);
  // Independent samples: binomial standard error <= 0.5 / sqrt(40,000) = 0.0025 (about 0.0005
  // at coverage 0.99). Measured: 0.9909 planned, 0.9904 audited; held to half of the 1% the
  // planner's audit test allows (at s = 0.2, patches of up to 0.04 m^2, the gap was 0.007).
  CHECK(std::abs(plan.audit.coverage - plan.guards.fraction()) <= 0.005);
}

TEST_CASE("shared patches: the picture colours each member triangle by its patch",
          "[patches][render]") {
  Plan plan;
  const Mesh grid = build_mesh(test::plane_raw(1.0, 0.0, 40));
  plan.patches = make_patches(grid, 0.3);
  const std::size_t n = plan.patches.count();
  REQUIRE(n < grid.triangle_count() / 10);
  // Every third patch seen, every third of the rest unreachable.
  plan.guards.covered.assign(n, 0);
  plan.guards.unreachable.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    plan.guards.covered[i] = i % 3 == 0, plan.guards.unreachable[i] = i % 3 == 1;
  const auto states = render::triangle_states(grid, plan);
  const auto whole = whole_triangle_patches(plan.patches, grid.triangle_count());
  for (std::size_t t = 0; t < grid.triangle_count(); ++t) {
    REQUIRE(whole[t] != kSplitTriangle);
    const std::size_t i = whole[t];
    CHECK(states[t] == (i % 3 == 0   ? render::CoverageState::Seen
                        : i % 3 == 1 ? render::CoverageState::Unreachable
                                     : render::CoverageState::NotSeen));
  }
  // Drawn whole: no triangle is cut into pieces, one colour per mesh triangle.
  const render::PlanPicture picture(grid, plan, "grid", render::ColourBy::Coverage, "top");
  CHECK(picture.split_triangles == 0u);
  CHECK(picture.scene.triangle_colours.size() == grid.triangle_count());
}
