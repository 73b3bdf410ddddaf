// Reachable free space: triangle-box overlap against polygon clipping, the flood fill against a
// plain BFS, and sealed / open boxes whose answers are known.
#include <catch2/catch.hpp>

#include <array>
#include <deque>
#include <limits>
#include <optional>

#include "core/error.hpp"
#include "core/free_space/enclosed_space.hpp"
#include "core/free_space/flood_fill.hpp"
#include "core/free_space/reachable_space.hpp"
#include "core/free_space/surface_raster.hpp"
#include "core/free_space/triangle_box.hpp"
#include "core/geometry/winding_number.hpp"
#include "core/random.hpp"
#include "tests/scenes.hpp"
#include "tests/winding_number.hpp"

using namespace sightline;

namespace {

// Brute force: clip the triangle by the box's six half-spaces (Sutherland-Hodgman); they meet
// when something is left.
bool clip_overlap(const Vec3& c, const Vec3& h, std::vector<Vec3> poly) {
  for (int axis = 0; axis < 3; ++axis) {
    for (double side : {-1.0, 1.0}) {
      const double bound = c[axis] + side * h[axis];
      std::vector<Vec3> out;
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec3& p = poly[i];
        const Vec3& q = poly[(i + 1) % poly.size()];
        const double dp = side * (bound - p[axis]), dq = side * (bound - q[axis]);  // >= 0 in
        if (dp >= 0) out.push_back(p);
        if ((dp >= 0) != (dq >= 0)) out.push_back(p + (q - p) * (dp / (dp - dq)));
      }
      poly = std::move(out);
      if (poly.empty()) return false;
    }
  }
  return true;
}

}  // namespace

TEST_CASE("triangle-box overlap agrees with polygon clipping", "[free_space]") {
  Rng rng = Rng::for_item(7, 1, 0);
  std::size_t overlaps = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 c(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const Vec3 h(rng.uniform(0.05, 0.6), rng.uniform(0.05, 0.6), rng.uniform(0.05, 0.6));
    const double s = rng.uniform(0.1, 2.0);
    const Vec3 a = s * rng.unit_vector(), b = s * rng.unit_vector(), d = s * rng.unit_vector();
    const bool sat = triangle_box_overlap(c, h, a, b, d);
    REQUIRE(sat == clip_overlap(c, h, {a, b, d}));
    overlaps += sat;
  }
  CHECK(overlaps > 2000);  // both answers exercised
  CHECK(overlaps < 18000);
  // Touching counts: a triangle lying in the box's face plane, and one meeting only a corner.
  CHECK(triangle_box_overlap(Vec3::Zero(), Vec3::Ones(), {1, -5, -5}, {1, 5, -5}, {1, 0, 5}));
  CHECK(triangle_box_overlap(Vec3::Zero(), Vec3::Ones(), {1, 1, 1}, {3, 1, 1}, {1, 3, 1}));
  // Separated only by an edge-cross-edge axis: its bounding box and plane both meet the box.
  // (Edge (-1, 1, 0) passes the box's edge x = y = 1 at x + y = 2.2; the plane cuts the box.)
  CHECK_FALSE(triangle_box_overlap(Vec3::Zero(), Vec3::Ones(), {1.6, 0.6, 0}, {0.6, 1.6, 0},
                                   {3.1, 3.1, -2}));
  CHECK(triangle_box_overlap(Vec3::Zero(), Vec3::Ones(), {1.4, 0.4, 0}, {0.4, 1.4, 0},
                             {3.1, 3.1, -2}));
}

TEST_CASE("scanline flood fill equals a plain BFS on random grids", "[free_space]") {
  for (std::uint64_t trial = 0; trial < 6; ++trial) {
    Rng rng = Rng::for_item(11, 2, trial);
    const VoxelIndex dims{static_cast<std::int64_t>(1 + rng.below(130)),
                          static_cast<std::int64_t>(1 + rng.below(20)),
                          static_cast<std::int64_t>(1 + rng.below(12))};
    const Aabb box{Vec3::Zero(), Vec3::Ones()};
    VoxelGrid blocked(box, dims);
    const double density = 0.2 + 0.1 * static_cast<double>(trial % 3);
    VoxelIndex v;
    for (v[2] = 0; v[2] < dims[2]; ++v[2])
      for (v[1] = 0; v[1] < dims[1]; ++v[1])
        for (v[0] = 0; v[0] < dims[0]; ++v[0])
          if (rng.uniform() < density) blocked.set(v);
    std::vector<VoxelIndex> seeds;
    for (int s = 0; s < 3; ++s) {
      seeds.push_back({static_cast<std::int64_t>(rng.below(static_cast<std::uint64_t>(dims[0]))),
                       static_cast<std::int64_t>(rng.below(static_cast<std::uint64_t>(dims[1]))),
                       static_cast<std::int64_t>(rng.below(static_cast<std::uint64_t>(dims[2])))});
    }
    const VoxelGrid filled = flood_fill(blocked, seeds);

    VoxelGrid seen(box, dims);
    std::deque<VoxelIndex> queue;
    for (const auto& s : seeds)
      if (!blocked.test(s) && !seen.test(s)) seen.set(s), queue.push_back(s);
    while (!queue.empty()) {
      const VoxelIndex u = queue.front();
      queue.pop_front();
      for (int axis = 0; axis < 3; ++axis) {
        for (int d : {-1, 1}) {
          VoxelIndex w = u;
          w[axis] += d;
          if (!blocked.inside(w) || blocked.test(w) || seen.test(w)) continue;
          seen.set(w);
          queue.push_back(w);
        }
      }
    }
    REQUIRE(filled.words() == seen.words());
  }
}

TEST_CASE("rasterised voxels are exactly those near the surface", "[free_space]") {
  // A square in z = 0.5 over a 10^3 grid of the unit box, clearance 0.12: a voxel is blocked
  // when its box grown by 0.12 meets the square (no voxel face lies on a threshold).
  const Mesh mesh = build_mesh(test::plane_raw(0.25, 0.5));
  VoxelGrid blocked(Aabb{Vec3(-0.5, -0.5, 0), Vec3(0.5, 0.5, 1)}, {10, 10, 10});
  rasterise_surface(mesh, 0.12, blocked);
  VoxelIndex v;
  for (v[2] = 0; v[2] < 10; ++v[2])
    for (v[1] = 0; v[1] < 10; ++v[1])
      for (v[0] = 0; v[0] < 10; ++v[0]) {
        const Vec3 c = blocked.centre(v);
        const bool near_z = std::abs(c.z() - 0.5) <= 0.05 + 0.12;
        const bool near_xy = std::abs(c.x()) <= 0.25 + 0.17 && std::abs(c.y()) <= 0.25 + 0.17;
        INFO(c.transpose());
        REQUIRE(blocked.test(v) == (near_z && near_xy));
      }
}

TEST_CASE("rasterising random triangles marks exactly the voxels the overlap test accepts",
          "[free_space]") {
  // Long triangles askew to the axes, whose bounding boxes hold far more voxels than their
  // planes cross: the per-row plane interval must not drop one.
  const Aabb box{Vec3::Zero(), Vec3::Ones()};
  for (std::uint64_t trial = 0; trial < 8; ++trial) {
    Rng rng = Rng::for_item(11, 3, trial);
    RawMesh raw;
    for (int k = 0; k < 3; ++k) raw.vertices.push_back({rng.uniform(), rng.uniform(), rng.uniform()});
    if (trial == 7) for (auto& p : raw.vertices) p.x() = 0.4;  // in a plane x = const
    if (trial == 6) {  // an edge along x: the normal's x component is exactly 0
      raw.vertices[1].y() = raw.vertices[0].y();
      raw.vertices[1].z() = raw.vertices[0].z();
    }
    raw.triangles = {{0, 1, 2}};
    const Mesh mesh = build_mesh(raw);
    const double clearance = 0.01 + 0.05 * rng.uniform();
    const VoxelIndex dims{17, 23, 19};
    VoxelGrid fast(box, dims), brute(box, dims);
    rasterise_surface(mesh, clearance, fast);
    const Vec3 half = 0.5 * brute.cell() + Vec3::Constant(clearance);
    VoxelIndex v;
    for (v[2] = 0; v[2] < dims[2]; ++v[2])
      for (v[1] = 0; v[1] < dims[1]; ++v[1])
        for (v[0] = 0; v[0] < dims[0]; ++v[0])
          if (triangle_box_overlap(brute.centre(v), half, mesh.corner(0, 0), mesh.corner(0, 1),
                                   mesh.corner(0, 2)))
            brute.set(v);
    INFO("trial " << trial);
    CHECK(brute.count() > 0);
    REQUIRE(fast.words() == brute.words());
  }
}

TEST_CASE("a box with a hole smaller than the clearance is sealed, a doorway lets the robot in",
          "[free_space]") {
  const Aabb ws{Vec3::Constant(-0.5), Vec3::Constant(1.5)};
  const Vec3 inside(0.5, 0.5, 0.5), outside(1.3, 0.5, 0.5);
  SECTION("1 mm hole, clearance 5 mm: nothing inside is reachable") {
    const Mesh mesh = build_mesh(test::box_with_hole_raw(Vec3::Zero(), Vec3::Ones(), 0.001));
    const Aabb tight{Vec3::Constant(-0.2), Vec3::Constant(1.4)};  // 320^3 voxels of 5 mm
    ReachableOptions o;
    o.max_voxels = 320 * 320 * 320;
    const ReachableSpace space(mesh, tight, 0.005, o);
    CHECK(space.stats().voxel_size == Approx(0.005));
    CHECK_FALSE(space.stats().coarsened);
    CHECK(space.contains(outside));
    CHECK_FALSE(space.contains(inside));
    // Reachable volume: the workspace less the box (1 m^3) and the blocked shell.
    CHECK(space.stats().reachable_volume < 1.6 * 1.6 * 1.6 - 1.0);
    CHECK(space.stats().reachable_volume > 1.6 * 1.6 * 1.6 - 1.1);
    // A start inside floods the inside only.
    o.start = inside;
    const ReachableSpace in(mesh, tight, 0.005, o);
    CHECK(in.contains(Vec3(0.1, 0.9, 0.2)));
    CHECK_FALSE(in.contains(outside));
    CHECK(in.stats().reachable_volume < 1.0);
    CHECK(in.stats().reachable_volume > 0.9);
  }
  SECTION("a 0.1 m doorway with clearance 0.02 m: inside and outside are one space") {
    const Mesh mesh = build_mesh(test::box_with_hole_raw(Vec3::Zero(), Vec3::Ones(), 0.1));
    ReachableOptions o;
    o.start = inside;
    const ReachableSpace space(mesh, ws, 0.02, o);
    CHECK(space.contains(inside));
    CHECK(space.contains(outside));
  }
  SECTION("the start must be free and inside the workspace") {
    const Mesh mesh = build_mesh(test::box_raw(Vec3::Zero(), Vec3::Ones()));
    ReachableOptions o;
    o.start = Vec3(1.001, 0.5, 0.5);  // 1 mm off a face, clearance 5 cm
    CHECK_THROWS_AS(ReachableSpace(mesh, ws, 0.05, o), ParameterError);
    try {
      ReachableSpace(mesh, ws, 0.05, o);
    } catch (const ParameterError& e) {
      CHECK(e.key() == "start");
    }
    o.start = Vec3(9, 9, 9);
    CHECK_THROWS_AS(ReachableSpace(mesh, ws, 0.05, o), ParameterError);
  }
}

TEST_CASE("the default start is the free boundary voxel nearest the model's min corner",
          "[free_space]") {
  const Mesh mesh = build_mesh(test::box_raw(Vec3::Zero(), Vec3::Ones()));
  const Aabb ws{Vec3::Constant(-1), Vec3::Constant(2)};
  ReachableOptions o;
  o.voxel_size = 0.1;
  const ReachableSpace space(mesh, ws, 0.05, o);
  REQUIRE(space.start());
  // Centres of the workspace's boundary voxels nearest (0, 0, 0): e.g. (-0.95, -0.05, -0.05).
  CHECK(space.start()->norm() == Approx(std::sqrt(0.95 * 0.95 + 2 * 0.05 * 0.05)));
  CHECK(space.start()->cwiseAbs().maxCoeff() == Approx(0.95));
  CHECK(space.contains(*space.start()));
}

TEST_CASE("the voxel budget coarsens the default grid and refuses an explicit voxel size",
          "[free_space]") {
  const Mesh mesh = build_mesh(test::box_raw(Vec3::Zero(), Vec3::Ones()));
  const Aabb ws{Vec3::Constant(-1), Vec3::Constant(2)};
  ReachableOptions o;
  o.max_voxels = 30 * 30 * 30;
  const ReachableSpace space(mesh, ws, 0.01, o);  // 300^3 wanted
  CHECK(space.stats().coarsened);
  CHECK(space.stats().voxels <= o.max_voxels);
  CHECK(space.stats().voxel_size >= 0.1);
  CHECK_FALSE(space.warning().empty());
  CHECK_FALSE(space.contains(Vec3::Constant(0.5)));  // still sealed
  o.voxel_size = 0.01;
  CHECK_THROWS_AS(ReachableSpace(mesh, ws, 0.01, o), ParameterError);
}

TEST_CASE("reachable intervals along rays agree with point queries", "[free_space]") {
  RawMesh raw = test::box_with_hole_raw(Vec3::Zero(), Vec3::Ones(), 0.3);
  test::append(raw, test::sphere_raw(Vec3(0.5, 0.5, 0.5), 0.2, 8, 16));
  const Mesh mesh = build_mesh(raw);
  const Aabb ws{Vec3::Constant(-0.5), Vec3::Constant(1.5)};
  ReachableOptions o;
  o.voxel_size = 0.04;
  const ReachableSpace space(mesh, ws, 0.02, o);
  std::vector<RayInterval> iv;
  std::size_t in = 0, total = 0;
  for (std::uint64_t r = 0; r < 200; ++r) {
    Rng rng = Rng::for_item(5, 3, r);
    const Vec3 o3(rng.uniform(-1, 2), rng.uniform(-1, 2), rng.uniform(-1, 2));
    const Vec3 d = rng.unit_vector();
    space.reachable_intervals(o3, d, 0.0, 4.0, iv);
    for (std::size_t k = 1; k < iv.size(); ++k) REQUIRE(iv[k].first > iv[k - 1].second);
    for (int s = 0; s < 400; ++s) {
      const double t = 4.0 * (s + 0.5) / 400.0;
      bool listed = false, near_end = false;
      for (const auto& [a, b] : iv) {
        listed = listed || (t >= a && t <= b);
        near_end = near_end || std::abs(t - a) < 1e-6 || std::abs(t - b) < 1e-6;
      }
      if (near_end) continue;
      const bool c = space.contains(o3 + t * d);
      REQUIRE(listed == c);
      in += c;
      ++total;
    }
  }
  CHECK(in > total / 10);
  CHECK(in < total);
}

TEST_CASE("fast winding number agrees with the exact sum on open and closed meshes",
          "[free_space]") {
  // An open box (hole of 0.4 m) with a closed cube inside: exact sums are the brute force.
  RawMesh raw = test::box_with_hole_raw(Vec3::Zero(), Vec3::Ones(), 0.4);
  test::append(raw, test::box_raw({0.3, 0.3, 0.3}, {0.5, 0.5, 0.5}));
  const Mesh mesh = build_mesh(raw);
  const WindingNumber fast(mesh);
  const WindingNumber split(mesh, {}, 0.05);  // triangles cut into pieces of at most 5 cm
  Rng rng = Rng::for_item(5, 11, 0);
  double worst = 0.0, worst_split = 0.0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 p(rng.uniform(-0.5, 1.5), rng.uniform(-0.5, 1.5), rng.uniform(-0.5, 1.5));
    const double exact = test::winding_number(mesh, p);
    worst = std::max(worst, std::abs(fast.at(p) - exact));
    worst_split = std::max(worst_split, std::abs(split.at(p) - exact));
  }
  CHECK(worst < 0.01);
  // Many small pieces put more clusters in the dipole far field: still far from deciding 0.5
  // wrongly (the rule's only use).
  CHECK(worst_split < 0.05);
  CHECK(fast.area() == Approx(mesh.surface_area));
  CHECK(split.area() == Approx(mesh.surface_area));
  // Only the closed cube: an integer everywhere off its surface.
  std::vector<std::uint8_t> cube(mesh.triangle_count(), 0);
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) cube[t] = mesh.object_ids[t] == 1;
  const WindingNumber solid(mesh, cube);
  CHECK(solid.at({0.4, 0.4, 0.4}) == Approx(1.0));
  CHECK(std::abs(solid.at({0.8, 0.4, 0.4})) < 1e-6);
  CHECK(std::abs(solid.at({9.0, -4.0, 3.0})) < 1e-9);
}

TEST_CASE("a box with a slit: the clearance seals it for a wide robot, the winding rule for any "
          "robot from outside, a start inside opens it",
          "[free_space]") {
  // A 1 m box with a 0.1 m square opening in its +x wall (one open object: no face behind it).
  const Mesh mesh = build_mesh(test::box_with_hole_raw(Vec3::Zero(), Vec3::Ones(), 0.1));
  REQUIRE_FALSE(mesh.closed);
  const Aabb ws{Vec3::Constant(-0.3), Vec3::Constant(1.3)};
  const Vec3 inside(0.5, 0.5, 0.5), outside(1.2, 0.5, 0.5);
  ReachableOptions o;
  o.max_voxels = 1u << 21;
  // {outside reached, inside reached, something blocked as enclosed}
  auto reaches = [&](double clearance) {
    const ReachableSpace s(mesh, ws, clearance, o);
    return std::array<bool, 3>{s.contains(outside), s.contains(inside), s.stats().enclosed_voxels > 0};
  };
  SECTION("robot wider than the slit (clearance 0.06): sealed whatever the rule") {
    o.block_enclosed = false;
    CHECK(reaches(0.06) == std::array<bool, 3>{true, false, false});
  }
  SECTION("narrower robot (clearance 0.01): with --enter-enclosed it gets in") {
    o.block_enclosed = false;
    CHECK(reaches(0.01) == std::array<bool, 3>{true, true, false});
  }
  SECTION("narrower robot, default rule: the inside (winding about 0.99) stays blocked") {
    const ReachableSpace space(mesh, ws, 0.01, o);
    CHECK(space.contains(outside));
    CHECK_FALSE(space.contains(inside));
    CHECK_FALSE(space.contains(Vec3(0.9, 0.5, 0.5)));  // just inside the slit
    CHECK(space.stats().enclosed_voxels > 0);
    // Every reachable voxel reads <= 0.5 by the exact sum (a sample of them).
    const VoxelGrid& r = space.reachable();
    std::size_t checked = 0;
    for (std::int64_t z = 0; z < r.dims()[2]; z += 7)
      for (std::int64_t y = 0; y < r.dims()[1]; y += 7)
        for (std::int64_t x = 0; x < r.dims()[0]; x += 7)
          if (r.test({x, y, z}) && ++checked)
            REQUIRE(std::abs(test::winding_number(mesh, r.centre({x, y, z}))) <= 0.5);
    CHECK(checked > 100);
  }
  SECTION("a start inside asks for the interior: the rule is off, the slit joins both sides") {
    o.start = inside;
    CHECK(reaches(0.01) == std::array<bool, 3>{true, true, false});
  }
  SECTION("a closed mesh has nothing to block (no winding evaluation)") {
    const Mesh box = build_mesh(test::box_raw(Vec3::Zero(), Vec3::Ones()));
    const ReachableSpace space(box, ws, 0.01, o);
    CHECK(space.stats().enclosed_voxels == 0);
    CHECK_FALSE(space.contains(inside));
  }
}

TEST_CASE("a deadline that has passed stops every step of the free-space build, leaving nothing "
          "reachable",
          "[free_space]") {
  CHECK(Deadline{}.never());
  CHECK_FALSE(Deadline::in(std::numeric_limits<double>::infinity()).expired());
  CHECK(Deadline::in(1e-12).expired());  // below a clock tick: already passed
  CHECK(Deadline::passed().expired());
  // The slit box (one open object), so that the winding rule has work to do.
  const Mesh mesh = build_mesh(test::box_with_hole_raw(Vec3::Zero(), Vec3::Ones(), 0.1));
  const Aabb ws{Vec3::Constant(-0.3), Vec3::Constant(1.3)};
  const Vec3 outside(1.2, 0.5, 0.5), near(1.09, 0.5, 0.5);
  SECTION("each step stops at its first check") {
    VoxelGrid blocked(ws, {32, 32, 32});
    DeadlineLatch raster(Deadline::passed());
    rasterise_surface(mesh, 0.01, blocked, &raster);
    CHECK(raster.hit());  // (workers may have marked a few triangles before their first check)
    VoxelGrid empty(ws, {32, 32, 32});
    DeadlineLatch flood(Deadline::passed());
    CHECK(flood_fill(empty, {{0, 0, 0}}, &flood).count() == 0);
    CHECK(flood.hit());
    const VoxelGrid everything = flood_fill(empty, {{0, 0, 0}});
    REQUIRE(everything.count() == everything.voxel_count());
    DeadlineLatch enclosed(Deadline::passed());
    CHECK(block_enclosed(mesh, std::nullopt, everything, empty, &enclosed) == 0);
    CHECK(enclosed.hit());
    CHECK(empty.count() == 0);
    // Without a deadline the same calls do their work.
    rasterise_surface(mesh, 0.01, blocked);
    CHECK(blocked.count() > 0);
    CHECK(block_enclosed(mesh, std::nullopt, everything, empty) > 0);
  }
  SECTION("the space is empty and says it timed out, with or without a start") {
    ReachableOptions o;
    o.voxel_size = 0.04;
    o.region = Aabb{Vec3::Constant(-0.1), Vec3::Constant(1.1)};  // workspace outside the grid
    const ReachableSpace full(mesh, ws, 0.03, o);
    REQUIRE(full.contains(outside));
    REQUIRE(full.contains(near));
    REQUIRE_FALSE(full.stats().timed_out);
    o.deadline = Deadline::passed();
    for (const std::optional<Vec3>& start : {std::optional<Vec3>{}, std::optional<Vec3>(outside)}) {
      o.start = start;
      const ReachableSpace space(mesh, ws, 0.03, o);
      CHECK(space.stats().timed_out);
      CHECK(space.stats().reachable_voxels == 0);
      CHECK(space.stats().reachable_volume == 0.0);
      CHECK_FALSE(space.start());
      CHECK_FALSE(space.contains(outside));
      CHECK_FALSE(space.contains(near));
      CHECK_FALSE(space.contains(Vec3(1.25, 1.25, 1.25)));  // outside the grid
      std::vector<RayInterval> parts;
      space.reachable_intervals(Vec3(-0.3, 0.5, 0.5), Vec3::UnitX(), 0.0, 1.6, parts);
      CHECK(parts.empty());
    }
    // A start outside the workspace is still the user's mistake.
    o.start = Vec3(9, 9, 9);
    CHECK_THROWS_AS(ReachableSpace(mesh, ws, 0.03, o), ParameterError);
  }
}
