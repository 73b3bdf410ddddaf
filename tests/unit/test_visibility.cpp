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

// The bound make_patches() promises: 2 * area / s^2 + triangles.
std::size_t patch_bound(const Mesh& mesh, double s) {
  return static_cast<std::size_t>(2.0 * mesh.surface_area / (s * s)) + mesh.triangle_count();
}

TEST_CASE("patch areas sum to the mesh area and respect the size bound", "[patches]") {
  const Mesh sphere = build_mesh(test::sphere_raw({0, 0, 0}, 1.0));
  for (double size : {1.0, 0.2, 0.05}) {
    const PatchSet set = make_patches(sphere, size);
    CHECK(set.total_area == Approx(sphere.surface_area).epsilon(1e-12));
    // No patch is above s^2 (an unsplit piece or a shared patch), so at least area / s^2.
    CHECK(static_cast<double>(set.count()) >= sphere.surface_area / (size * size));
    CHECK(set.count() <= patch_bound(sphere, size));
    // Every triangle's pieces: areas sum exactly (halvings), the piece index matches the order
    // triangle_pieces() draws them in, and each piece's centre is its centroid. A triangle
    // in a shared patch (small triangles at the larger sizes) is one whole piece of it.
    std::vector<double> per_triangle(sphere.triangle_count(), 0.0);
    std::vector<std::size_t> pieces(sphere.triangle_count(), 0);
    for (std::size_t i = 0; i < set.count(); ++i) {
      const Patch& p = set.patches[i];
      if (set.shared(i)) {
        for (auto t : set.triangles_of(i)) per_triangle[t] += sphere.areas[t], ++pieces[t];
      } else {
        per_triangle[p.triangle] += p.area, ++pieces[p.triangle];
      }
    }
    for (std::size_t t = 0; t < sphere.triangle_count(); t += 97) {
      CHECK(per_triangle[t] == Approx(sphere.areas[t]).epsilon(1e-14));
      CHECK(piece_count(sphere, t, size) == pieces[t]);
    }
    for (std::size_t i = 0; i < set.count(); i += 101) {
      const Patch& p = set.patches[i];
      const auto corners = triangle_pieces(sphere, p.triangle, size);
      REQUIRE(p.piece < corners.size());
      const auto& c = corners[p.piece];
      CHECK((p.centre - (c[0] + c[1] + c[2]) / 3.0).norm() < 1e-12);
      if (!set.shared(i))
        CHECK(0.5 * (c[1] - c[0]).cross(c[2] - c[0]).norm() == Approx(p.area).epsilon(1e-9));
    }
  }
  const Mesh cube = build_mesh(test::box_raw({0, 0, 0}, {1, 1, 1}));
  // Each right triangle of the unit cube (area 1/2) is bisected into right isosceles halves
  // while its area is above s^2 = 0.01: six times, 64 pieces of area 1/128 (hypotenuse 0.177,
  // still above s, but the area rule stops it).
  const PatchSet set = make_patches(cube, 0.1);
  CHECK(set.count() == 12u * 64u);
  for (const auto& p : set.patches) CHECK(p.area == 0.5 / 64.0);
  // At s = 1 the area rule stops at once, and each face's two triangles (coplanar, area
  // 1 = s^2, corners within s of either centroid) share one patch: one per face.
  CHECK(make_patches(cube, 1.0).count() == 6u);
  CHECK(default_patch_size(cube, kInf) == Approx(std::sqrt(3.0) / 100.0));
  CHECK(default_patch_size(cube, 0.2) == Approx(0.01));
  CHECK_THROWS_AS(make_patches(cube, 0.0), ParameterError);
  CHECK_THROWS_AS(make_patches(cube, 1e-6), ParameterError);
  // The piece count never grows with the size; sharing only lowers the patch count below it.
  std::size_t last = SIZE_MAX;
  for (double s : {0.02, 0.03, 0.05, 0.08, 0.13, 0.21}) {
    std::size_t n = 0;
    for (std::size_t t = 0; t < sphere.triangle_count(); ++t) n += piece_count(sphere, t, s);
    CHECK(n <= last);
    CHECK(make_patches(sphere, s).count() <= n);
    last = n;
  }
}

TEST_CASE("patch counts follow the area on slivers and CAD-like strips", "[patches]") {
  // A fan of 200 slivers around the origin: 10 m long, 1 cm wide at the rim (area 0.05 m^2
  // each). n x n splitting at s = 0.1 made 100^2 = 10,000 patches per sliver.
  RawMesh fan;
  fan.vertices.push_back({0, 0, 0});
  const int slivers = 200;
  const double r = 10.0, step = 0.01 / r;  // radians per sliver: a 1 cm rim
  for (int i = 0; i <= slivers; ++i)
    fan.vertices.push_back({r * std::cos(i * step), r * std::sin(i * step), 0.0});
  for (int i = 0; i < slivers; ++i)
    fan.triangles.push_back({0, static_cast<std::uint32_t>(i + 1), static_cast<std::uint32_t>(i + 2)});
  const Mesh fan_mesh = build_mesh(fan);
  for (double s : {0.1, 0.03, 0.01}) {
    const PatchSet set = make_patches(fan_mesh, s);
    INFO("s = " << s);
    CHECK(set.count() <= patch_bound(fan_mesh, s));
    // Halvings are exact, so each triangle's pieces sum to its area up to the round-off of the
    // additions themselves.
    std::vector<double> per_triangle(fan_mesh.triangle_count(), 0.0);
    for (const auto& p : set.patches) per_triangle[p.triangle] += p.area;
    for (std::size_t t = 0; t < per_triangle.size(); ++t)
      CHECK(per_triangle[t] == Approx(fan_mesh.areas[t]).epsilon(1e-13));
    CHECK(set.total_area == Approx(fan_mesh.surface_area).epsilon(1e-10));
  }
  // At s = 0.1 each sliver (area 0.05) is halved three times (to 0.00625 <= s^2): 8 pieces;
  // at s = 1 (area <= s^2) each stays whole.
  CHECK(make_patches(fan_mesh, 0.1).count() == 200u * 8u);
  CHECK(make_patches(fan_mesh, 1.0).count() == 200u);

  // A CAD-like strip: a 20 m x 5 cm fillet band of 400 long thin triangles (window frames,
  // wall strips), plus a 2 m x 2 m plate in two triangles.
  RawMesh strip;
  const int n = 200;
  for (int i = 0; i <= n; ++i) {
    strip.vertices.push_back({20.0 * i / n, 0.0, 0.0});
    strip.vertices.push_back({20.0 * i / n + 0.3, 0.05, 0.02});  // sheared: long diagonals
  }
  for (int i = 0; i < n; ++i) {
    const auto a = static_cast<std::uint32_t>(2 * i);
    strip.triangles.push_back({a, a + 2, a + 1});
    strip.triangles.push_back({a + 1, a + 2, a + 3});
  }
  test::append(strip, test::plane_raw(1.0, 1.0));
  const Mesh strip_mesh = build_mesh(strip);
  for (double s : {0.2, 0.05, 0.02}) {
    const PatchSet set = make_patches(strip_mesh, s);
    INFO("s = " << s);
    CHECK(set.count() <= patch_bound(strip_mesh, s));
    CHECK(set.total_area == Approx(strip_mesh.surface_area).epsilon(1e-10));
  }
}

TEST_CASE("the default patch size grows to fit the budget, an explicit one over it fails", "[patches]") {
  const Mesh cube = build_mesh(test::box_raw({0, 0, 0}, {1, 1, 1}));
  std::string warning;
  // Default size diag / 100 = 0.0173 m: 12 * 2^11 = 24,576 patches (area 0.5 / 2048 < s^2).
  const PatchSet full = make_patches_within_budget(cube, 0.0, kInf, warning);
  CHECK(warning.empty());
  CHECK(full.count() == 12u * 2048u);
  CHECK(full.patch_size == Approx(std::sqrt(3.0) / 100.0));
  // A budget of 1,000: the size grows until at most 1,000 patches (12 * 64 = 768 fit).
  const PatchSet grown = make_patches_within_budget(cube, 0.0, kInf, warning, 1000);
  CHECK(grown.count() <= 1000u);
  CHECK(grown.count() >= 12u * 64u);
  CHECK(grown.patch_size > full.patch_size);
  CHECK(warning.find("using") != std::string::npos);
  CHECK(grown.total_area == Approx(6.0).epsilon(1e-12));
  // An explicit size over the budget is the user's error.
  CHECK_THROWS_AS(make_patches_within_budget(cube, 0.0173, kInf, warning, 1000), ParameterError);
  // No size fits a budget below the triangle count.
  CHECK_THROWS_AS(make_patches_within_budget(cube, 0.0, kInf, warning, 10), GeometryError);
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
  Patch p{{0, 0, 0}, {0, 0, 1}, 1.0, 0, 0};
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
