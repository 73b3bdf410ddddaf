// Known answers for patches, the ray caster and the visibility kernel.
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "core/free_space/free_space.hpp"
#include "core/parallel.hpp"
#include "core/geometry/patches.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/guards/view_region.hpp"
#include "core/geometry/visibility.hpp"
#include "tests/scenes.hpp"

using namespace sightline;

namespace {

double seen_area(const VisibilityKernel& k, const Vec3& v) { return k.visible_area(v); }

}  // namespace

TEST_CASE("patch areas sum to the mesh area and respect the size bound", "[patches]") {
  const Mesh sphere = build_mesh(test::sphere_raw({0, 0, 0}, 1.0));
  for (double size : {1.0, 0.2, 0.05}) {
    const PatchSet set = make_patches(sphere, size);
    CHECK(set.total_area == Approx(sphere.surface_area).epsilon(1e-12));
    CHECK(set.count() >= sphere.triangle_count());
  }
  const Mesh cube = build_mesh(test::box_raw({0, 0, 0}, {1, 1, 1}));
  // Each right triangle of the unit cube has a longest edge sqrt(2): n = ceil(sqrt2/0.1) = 15.
  const PatchSet set = make_patches(cube, 0.1);
  CHECK(set.count() == 12u * 15u * 15u);
  for (const auto& p : set.patches) CHECK(p.area == Approx(0.5 / 225.0));
  CHECK(default_patch_size(cube, kInf) == Approx(std::sqrt(3.0) / 100.0));
  CHECK(default_patch_size(cube, 0.2) == Approx(0.01));
  CHECK_THROWS_AS(make_patches(cube, 0.0), ParameterError);
  CHECK_THROWS_AS(make_patches(cube, 1e-6), ParameterError);
}

TEST_CASE("ray caster answers occlusion, first hit and distance on a cube", "[raycast]") {
  const Mesh cube = build_mesh(test::box_raw({-1, -1, -1}, {1, 1, 1}));
  RayCaster rc(cube);
  CHECK(rc.occluded({0, 0, 5}, {0, 0, -5}));
  CHECK_FALSE(rc.occluded({0, 0, 5}, {0, 0, 1.5}));
  CHECK_FALSE(rc.occluded({2, 0, 5}, {2, 0, -5}));
  const Hit h = rc.first_hit({{0, 0, 5}, {0, 0, -1}, 0.0, kInf});
  REQUIRE(h.hit());
  CHECK(h.distance == Approx(4.0));
  CHECK_FALSE(h.back_face);
  const Hit inside = rc.first_hit({{0, 0, 0}, {0, 0, 1}, 0.0, kInf});
  REQUIRE(inside.hit());
  CHECK(inside.back_face);
  CHECK(rc.distance_to_surface({0, 0, 3}) == Approx(2.0));
  CHECK(rc.distance_to_surface({2, 2, 1}) == Approx(std::sqrt(2.0)));
  CHECK(rc.distance_to_surface({0, 0, 3}, 1.0) == kInf);

  // Batched forms agree with single queries in every batch mode.
  std::vector<Segment> segs;
  for (int i = 0; i < 100; ++i) {
    const double x = -3.0 + 0.06 * i;
    segs.push_back({{x, 0.3, 5}, {x, 0.3, -5}});
  }
  for (auto mode : {OcclusionBatchMode::Single, OcclusionBatchMode::Stream,
                    OcclusionBatchMode::Packet16}) {
    rc.set_batch_mode(mode);
    std::vector<std::uint8_t> blocked(segs.size());
    rc.occluded(segs, blocked);
    for (std::size_t i = 0; i < segs.size(); ++i) {
      CHECK(static_cast<bool>(blocked[i]) == rc.occluded(segs[i].from, segs[i].to));
      CHECK(static_cast<bool>(blocked[i]) == (std::abs(segs[i].from.x()) <= 1.0));
    }
  }
  std::vector<Ray> rays = {{{0, 0, 5}, {0, 0, -1}, 0, kInf}, {{5, 5, 5}, {0, 0, -1}, 0, kInf}};
  std::vector<Hit> hits(2);
  rc.first_hits(rays, hits);
  CHECK(hits[0].hit());
  CHECK(hits[0].distance == Approx(4.0));
  CHECK_FALSE(hits[1].hit());
}

TEST_CASE("a model far from the origin is recentred and stays precise", "[raycast]") {
  const Vec3 far(1e7, -3e7, 2e7);
  const Mesh cube = build_mesh(test::box_raw(far + Vec3(-1, -1, -1), far + Vec3(1, 1, 1)));
  RayCaster rc(cube);
  const Hit h = rc.first_hit({far + Vec3(0, 0, 5), {0, 0, -1}, 0.0, kInf});
  REQUIRE(h.hit());
  CHECK(h.distance == Approx(4.0).margin(1e-4));
}

TEST_CASE("a cube of side 2 seen from (0,0,5) at 60 degrees shows exactly its top face",
          "[visibility]") {
  const Mesh cube = build_mesh(test::box_raw({-1, -1, -1}, {1, 1, 1}));
  RayCaster rc(cube);
  const PatchSet patches = make_patches(cube, 0.1);
  SensorConstraints s;
  s.max_incidence_deg = 60;
  VisibilityKernel k(rc, patches, s);
  CHECK(seen_area(k, {0, 0, 5}) / patches.total_area == Approx(1.0 / 6.0).epsilon(1e-9));
}

TEST_CASE("from 0.5 above a face at a 30 degree limit the seen set is a disc", "[visibility]") {
  const Mesh cube = build_mesh(test::box_raw({-1, -1, -1}, {1, 1, 1}));
  RayCaster rc(cube);
  const PatchSet patches = make_patches(cube, 0.01);
  SensorConstraints s;
  s.max_incidence_deg = 30;
  VisibilityKernel k(rc, patches, s);
  const double r = 0.5 * std::tan(deg_to_rad(30));
  // Patch resolution: the disc's boundary band of width ~ one patch size.
  CHECK(seen_area(k, {0, 0, 1.5}) == Approx(kPi * r * r).margin(2 * kPi * r * 0.01));
}

TEST_CASE("range cuts a large plane to a disc of area pi R^2", "[visibility]") {
  const Mesh plane = build_mesh(test::plane_raw(10.0, 0.0, 4));
  RayCaster rc(plane);
  const PatchSet patches = make_patches(plane, 0.05);
  SensorConstraints s;
  s.max_range = 5.0;
  s.max_incidence_deg = 90;
  VisibilityKernel k(rc, patches, s);
  // From height 1 the range sphere meets the plane in a disc of radius sqrt(25 - 1).
  CHECK(seen_area(k, {0, 0, 1}) == Approx(kPi * 24.0).margin(2 * kPi * 5 * 0.05));
  // Min range removes the inner disc of radius sqrt(4 - 1).
  s.min_range = 2.0;
  VisibilityKernel k2(rc, patches, s);
  CHECK(seen_area(k2, {0, 0, 1}) == Approx(kPi * (24.0 - 3.0)).margin(2 * kPi * 7 * 0.05));
}

TEST_CASE("an occluder hides its shadow", "[visibility]") {
  RawMesh raw = test::plane_raw(5.0, 0.0, 2);
  test::append(raw, test::plane_raw(1.0, 1.0, 1));
  const Mesh scene = build_mesh(raw);
  RayCaster rc(scene);
  const PatchSet patches = make_patches(scene, 0.05);
  SensorConstraints s;
  s.max_incidence_deg = 90;
  VisibilityKernel k(rc, patches, s);
  // From (0,0,2) the unit-half-width occluder at z=1 shadows [-2,2]^2 of the floor.
  CHECK(seen_area(k, {0, 0, 2}) == Approx(100.0 - 16.0 + 4.0).margin(4 * 4 * 0.05));
}

TEST_CASE("a point inside a closed sphere sees all of it two-sided, none one-sided",
          "[visibility]") {
  const Mesh sphere = build_mesh(test::sphere_raw({0, 0, 0}, 1.0));
  RayCaster rc(sphere);
  const PatchSet patches = make_patches(sphere, 0.1);
  SensorConstraints s;
  s.max_incidence_deg = 90;
  s.two_sided = true;
  VisibilityKernel two(rc, patches, s);
  CHECK(seen_area(two, {0.1, -0.2, 0.05}) == Approx(patches.total_area).epsilon(1e-12));
  s.two_sided = false;
  VisibilityKernel one(rc, patches, s);
  CHECK(seen_area(one, {0.1, -0.2, 0.05}) == 0.0);
}

TEST_CASE("visibility of many viewpoints is identical on 1 and 2 threads", "[visibility]") {
  const Mesh sphere = build_mesh(test::sphere_raw({0, 0, 0}, 1.0));
  RayCaster rc(sphere);
  const PatchSet patches = make_patches(sphere, 0.05);
  SensorConstraints s;
  s.max_range = 2.5;
  VisibilityKernel k(rc, patches, s);
  std::vector<Vec3> views;
  Rng rng(7);
  for (int i = 0; i < 64; ++i) views.push_back(rng.unit_vector() * rng.uniform(1.2, 3.0));
  std::vector<std::vector<std::uint32_t>> one, two;
  {
    ThreadLimit limit(1);
    one = k.visible_from_each(views);
  }
  {
    ThreadLimit limit(2);
    two = k.visible_from_each(views);
  }
  CHECK(one == two);
  // Brute force: every patch tested on its own agrees with the batched kernel.
  for (std::size_t v = 0; v < 8; ++v) {
    std::vector<std::uint32_t> brute;
    for (std::uint32_t id = 0; id < patches.count(); ++id)
      if (k.sees(views[v], id)) brute.push_back(id);
    CHECK(brute == one[v]);
  }
}

TEST_CASE("view region samples satisfy range and incidence and fill the volume", "[sampling]") {
  Patch p{{0, 0, 0}, {0, 0, 1}, 1.0, 0};
  SensorConstraints s;
  s.max_range = 2.0;
  s.min_range = 0.5;
  s.max_incidence_deg = 45;
  const ViewRegion region = view_region(p, s, 100.0);
  Rng rng(3);
  double mean_r3 = 0.0;
  const int n = 20000;
  int inner_cone = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3 c = sample_view_point(region, rng);
    const double r = c.norm();
    REQUIRE(r >= 0.5 - 1e-12);
    REQUIRE(r <= 2.0 + 1e-12);
    REQUIRE(c.z() / r >= std::cos(deg_to_rad(45)) - 1e-12);
    mean_r3 += r * r * r;
    if (c.z() / r >= std::cos(deg_to_rad(30))) ++inner_cone;
  }
  // r^3 is uniform in [0.5^3, 2^3]; the 30-degree cap holds its solid-angle share.
  CHECK(mean_r3 / n == Approx((0.125 + 8.0) / 2).epsilon(0.02));
  const double share = (1 - std::cos(deg_to_rad(30))) / (1 - std::cos(deg_to_rad(45)));
  CHECK(static_cast<double>(inner_cone) / n == Approx(share).epsilon(0.03));
}

TEST_CASE("free space excludes solids, clearance and the outside of the workspace", "[free]") {
  const Mesh cube = build_mesh(test::box_raw({-1, -1, -1}, {1, 1, 1}));
  RayCaster rc(cube);
  FreeSpace fs(rc, cube, cube.bbox.grown(3.0), 0.5);
  CHECK_FALSE(fs.is_free({0, 0, 0}));        // inside the solid
  CHECK_FALSE(fs.is_free({0, 0, 1.3}));      // closer than the clearance
  CHECK(fs.is_free({0, 0, 1.6}));
  CHECK_FALSE(fs.is_free({0, 0, 4.5}));      // outside the workspace
  CHECK(fs.segment_free({-2, 0, 1.6}, {2, 0, 1.6}));
  CHECK_FALSE(fs.segment_free({-2, 0, 1.4}, {2, 0, 1.4}));  // ends are clear, the middle is not
  CHECK_FALSE(fs.segment_free({-2, 0, 0}, {2, 0, 0}));      // crosses the cube
  // Passing the edge diagonally: distance to the edge (1,1,z) is |(x,y) - (1,1)|.
  CHECK(fs.segment_free({3, -0.5, 0}, {-0.5, 3, 0}) == (std::sqrt(2.0) * 1.25 - std::sqrt(2.0) >= 0.5));
  CHECK_THROWS_AS(FreeSpace(rc, cube, cube.bbox, -1.0), ParameterError);
}
