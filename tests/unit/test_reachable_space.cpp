// Reachable free space: triangle-box overlap against polygon clipping, the flood fill against a
// plain BFS, and sealed / open boxes whose answers are known.
#include <catch2/catch.hpp>

#include <array>
#include <deque>
#include <limits>
#include <optional>

#include "core/error.hpp"
#include "core/free_space/enclosed_space.hpp"
#include "core/free_space/free_space.hpp"
#include "core/free_space/reachable_space.hpp"
#include "core/free_space/sparse_grid.hpp"
#include "core/free_space/triangle_box.hpp"
#include "core/geometry/patches.hpp"
#include "core/geometry/ray_box.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/visibility.hpp"
#include "core/geometry/winding_gradient.hpp"
#include "core/geometry/winding_number.hpp"
#include "core/guards/unreachable_patches.hpp"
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

// The straightforward walk: one unit_at() unit after another, the exit point read back by
// clamp_axis, as SparseFreeGrid::walk did before it stepped over whole unreached leaves and
// blocks.
std::vector<RayInterval> reference_walk(const SparseFreeGrid& g, const Vec3& o, const Vec3& d,
                                        double ta, double tb) {
  std::vector<RayInterval> out;
  double t = ta;
  VoxelIndex v;
  for (int i = 0; i < 3; ++i) v[i] = g.clamp_axis(i, o[i] + t * d[i]);
  for (;;) {
    const GridUnit u = g.unit_at(v);
    const Aabb ub = g.unit_box(u);
    double t_exit = kInf;
    int axis = -1;
    for (int i = 0; i < 3; ++i) {
      if (d[i] == 0.0) continue;
      const double te = ((d[i] > 0.0 ? ub.max[i] : ub.min[i]) - o[i]) / d[i];
      if (te < t_exit) t_exit = te, axis = i;
    }
    t_exit = std::min(tb, std::max(t, t_exit));
    if (u.reached) {
      if (!out.empty() && out.back().second >= t)
        out.back().second = t_exit;
      else
        out.emplace_back(t, t_exit);
    }
    if (axis < 0 || t_exit >= tb) return out;
    t = t_exit;
    const Vec3 q = o + t * d;
    for (int i = 0; i < 3; ++i) v[i] = std::clamp(g.clamp_axis(i, q[i]), u.lo[i], u.hi[i] - 1);
    v[axis] = d[axis] > 0.0 ? u.hi[axis] : u.lo[axis] - 1;
    if (!g.inside(v)) return out;
  }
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

TEST_CASE(
    "sparse grid: free voxels are those beyond the free distance, the flood equals a plain "
    "BFS",
    "[free_space]") {
  // Random triangles in a box whose grid has homogeneous blocks, homogeneous tiles, leaves and
  // partial units at its far faces: every voxel's free state against the brute-force distance
  // over all triangles, and the reach against a BFS over voxels.
  for (std::uint64_t trial = 0; trial < 3; ++trial) {
    Rng rng = Rng::for_item(11, 2, trial);
    RawMesh raw;
    for (int t = 0; t < 12; ++t) {
      const Vec3 c(rng.uniform(0.2, 1.0), rng.uniform(0.2, 0.8), rng.uniform(0.1, 0.5));
      const double s = rng.uniform(0.02, 0.3);
      RawMesh tri;
      tri.vertices = {c, c + s * rng.unit_vector(), c + s * rng.unit_vector()};
      tri.triangles = {{0, 1, 2}};
      test::append(raw, tri);
    }
    const Mesh mesh = build_mesh(raw);
    const Aabb box{Vec3::Zero(), Vec3(1.3, 1.01, 0.61)};
    const double h = 0.01, r = 0.03 + 0.01 * static_cast<double>(trial);
    const SparseFreeGrid grid(mesh, box, h, r, std::size_t{1} << 30, "free_space_memory");
    const VoxelIndex n = grid.dims();
    REQUIRE(n == VoxelIndex{130, 101, 61});
    CHECK(grid.active_voxels() > 0);
    CHECK(grid.active_voxels() < grid.voxel_count() / 2);
    std::vector<std::uint8_t> free(grid.voxel_count());
    auto flat = [&](const VoxelIndex& v) {
      return static_cast<std::size_t>((v[2] * n[1] + v[1]) * n[0] + v[0]);
    };
    VoxelIndex v;
    std::size_t blocked = 0;
    for (v[2] = 0; v[2] < n[2]; ++v[2])
      for (v[1] = 0; v[1] < n[1]; ++v[1])
        for (v[0] = 0; v[0] < n[0]; ++v[0]) {
          const Vec3 c = grid.centre(v);
          double d2 = kInf;
          for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
            d2 = std::min(d2, point_triangle_distance2(c, mesh.corner(t, 0), mesh.corner(t, 1),
                                                       mesh.corner(t, 2)));
          free[flat(v)] = d2 >= r * r;
          blocked += !free[flat(v)];
          INFO(c.transpose() << " distance " << std::sqrt(d2));
          REQUIRE(grid.voxel_free(v) == (free[flat(v)] != 0));
        }
    CHECK(blocked > 1000);
    SparseFreeGrid flooded = grid;
    std::optional<Vec3> start;
    flooded.flood_from_boundary(Vec3::Zero(), start, nullptr);
    REQUIRE(start);
    std::vector<std::uint8_t> seen(free.size(), 0);
    std::deque<VoxelIndex> queue;
    for (v[2] = 0; v[2] < n[2]; ++v[2])
      for (v[1] = 0; v[1] < n[1]; ++v[1])
        for (v[0] = 0; v[0] < n[0]; ++v[0]) {
          const bool face = v[0] == 0 || v[1] == 0 || v[2] == 0 || v[0] == n[0] - 1 ||
                            v[1] == n[1] - 1 || v[2] == n[2] - 1;
          if (face && free[flat(v)]) seen[flat(v)] = 1, queue.push_back(v);
        }
    while (!queue.empty()) {
      const VoxelIndex u = queue.front();
      queue.pop_front();
      for (int axis = 0; axis < 3; ++axis)
        for (int d : {-1, 1}) {
          VoxelIndex w = u;
          w[axis] += d;
          if (!grid.inside(w) || !free[flat(w)] || seen[flat(w)]) continue;
          seen[flat(w)] = 1;
          queue.push_back(w);
        }
    }
    std::size_t reached = 0;
    for (v[2] = 0; v[2] < n[2]; ++v[2])
      for (v[1] = 0; v[1] < n[1]; ++v[1])
        for (v[0] = 0; v[0] < n[0]; ++v[0]) {
          INFO(grid.centre(v).transpose());
          REQUIRE(flooded.voxel_reached(v) == (seen[flat(v)] != 0));
          reached += seen[flat(v)];
        }
    CHECK(flooded.reached_voxels() == reached);
    // A seed inside: the same component as the BFS from the boundary (every free voxel here
    // touches the outside).
    SparseFreeGrid seeded = grid;
    seeded.flood({{65, 50, 30}});
    CHECK(seeded.reached_voxels() == reached);
  }
}

TEST_CASE("point-triangle distance agrees with dense sampling of the triangle", "[free_space]") {
  Rng rng = Rng::for_item(7, 9, 0);
  for (int i = 0; i < 300; ++i) {
    const Vec3 a = rng.unit_vector(), b = rng.unit_vector(), c = rng.unit_vector();
    const Vec3 p = 1.5 * rng.unit_vector() * rng.uniform();
    double best = kInf;
    for (int u = 0; u <= 200; ++u)
      for (int w = 0; u + w <= 200; ++w)
        best = std::min(best, (a + (b - a) * (u / 200.0) + (c - a) * (w / 200.0) - p).norm());
    const double d = std::sqrt(point_triangle_distance2(p, a, b, c));
    REQUIRE(d <= best + 1e-12);
    REQUIRE(d >= best - 0.02);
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
    o.voxel_size = 0.005;
    const ReachableSpace space(mesh, tight, 0.005, o);
    CHECK(space.stats().voxel_size == Approx(0.005));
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

TEST_CASE("over the memory budget the grid is an error naming the flag, never coarsened",
          "[free_space]") {
  const Mesh mesh = build_mesh(test::box_raw(Vec3::Zero(), Vec3::Ones()));
  const Aabb ws{Vec3::Constant(-1), Vec3::Constant(2)};
  ReachableOptions o;
  o.memory_budget = 100'000;  // 100 kB: the leaves along the box's faces need more
  CHECK_THROWS_AS(ReachableSpace(mesh, ws, 0.01, o), ParameterError);
  try {
    ReachableSpace(mesh, ws, 0.01, o);
  } catch (const ParameterError& e) {
    CHECK(e.key() == "free_space_memory");
  }
  o.memory_budget = ReachableOptions::kDefaultMemoryBudget;
  const ReachableSpace space(mesh, ws, 0.01, o);
  CHECK(space.stats().voxel_size == Approx(0.005));  // half the clearance
  CHECK(space.stats().memory_bytes > 100'000);
  CHECK(space.stats().memory_bytes < 200'000'000);
  CHECK(space.stats().active_voxels < space.stats().voxels / 10);
  CHECK(space.warning().empty());
  CHECK_FALSE(space.contains(Vec3::Constant(0.5)));
  CHECK(space.contains(Vec3::Constant(1.5)));
}

TEST_CASE("the voxel walk meets the units of the straightforward walk", "[free_space]") {
  // A closed 3 m box (its inside free but not reached: no enclosed rule) holding a sphere, at
  // 0.02 m voxels: a homogeneous unreached block inside, leaves with and without reached
  // voxels at the walls, reached homogeneous tiles and blocks outside.
  RawMesh raw = test::box_raw(Vec3::Zero(), Vec3::Constant(3.0));
  test::append(raw, test::sphere_raw(Vec3(1.0, 1.2, 1.4), 0.5, 8, 16));
  const Mesh mesh = build_mesh(raw);
  const Aabb ws{Vec3::Constant(-0.5), Vec3::Constant(3.5)};
  ReachableOptions o;
  o.voxel_size = 0.02;
  o.block_enclosed = false;
  const ReachableSpace space(mesh, ws, 0.04, o);
  const SparseFreeGrid& g = space.grid();
  REQUIRE_FALSE(space.all_free_reachable());
  std::size_t crossing = 0, hits = 0;
  std::vector<RayInterval> walked, first;
  for (std::uint64_t r = 0; r < 400; ++r) {
    Rng rng = Rng::for_item(7, 11, r);
    const Vec3 origin(rng.uniform(-0.4, 3.4), rng.uniform(-0.4, 3.4), rng.uniform(-0.4, 3.4));
    Vec3 d = rng.unit_vector();
    if (r % 8 == 0) d = Vec3(d[0], 0.0, r % 16 == 0 ? 0.0 : d[2]).normalized();  // axis-parallel
    double ta = 0.0, tb = rng.uniform(0.3, 6.0);
    REQUIRE(clip_ray_to_box(g.box(), origin, d, ta, tb));
    const std::vector<RayInterval> want = reference_walk(g, origin, d, ta, tb);
    walked.clear();
    g.walk(origin, d, ta, tb, walked, false);
    REQUIRE(walked.size() == want.size());
    for (std::size_t k = 0; k < want.size(); ++k) {
      CHECK(walked[k].first == want[k].first);
      CHECK(walked[k].second == want[k].second);
    }
    first.clear();
    g.walk(origin, d, ta, tb, first, true);
    REQUIRE(first.empty() == want.empty());
    if (!want.empty()) CHECK(first.front().first == want.front().first);
    hits += !want.empty();
    crossing += !want.empty() && !space.contains(origin + ta * d);
  }
  // Both kinds of ray occur: ones that start outside reach and meet it, and ones that never do.
  CHECK(crossing > 20);
  CHECK(hits < 400);
}

TEST_CASE("unreachable patches: the rest of the rays only on the rim, where they clear marks",
          "[free_space]") {
  // A 2 m box facing in, entered by no robot of clearance 0.2 (its hole is 0.3 m), seen from
  // outside through the hole only: patches facing the hole pass, most others are marked.
  RawMesh raw = test::box_with_hole_raw(Vec3::Zero(), Vec3::Constant(2.0), 0.3);
  for (auto& tri : raw.triangles) std::swap(tri[1], tri[2]);
  const Mesh mesh = build_mesh(raw);
  const Aabb ws = mesh.bbox.grown(2.0);
  ReachableOptions o;
  o.block_enclosed = false;
  const ReachableSpace reach(mesh, ws, 0.2, o);
  const RayCaster caster(mesh);
  const FreeSpace space(caster, mesh, ws, 0.2, &reach);
  const PatchSet patches = make_patches(mesh, 0.2);
  const VisibilityKernel kernel(caster, patches, SensorConstraints{});
  const std::vector<std::uint8_t> first =
      classify_unreachable_patches(kernel, space, 3, kUnreachableFirstRays);
  const std::vector<std::uint8_t> all = classify_unreachable_patches(kernel, space, 3, 64);
  REQUIRE(first.size() == patches.count());
  REQUIRE(all.size() == patches.count());
  std::size_t marked = 0, passed = 0, cleared = 0;
  for (std::size_t i = 0; i < patches.count(); ++i) {
    marked += all[i];
    passed += !first[i];
    // More rays only clear marks, and only next to a patch that passed the first rays.
    if (!first[i]) CHECK_FALSE(all[i]);
    if (!first[i] || all[i]) continue;
    ++cleared;
    bool rim = false;
    for (std::size_t j = 0; j < patches.count() && !rim; ++j)
      rim = !first[j] &&
            (patches.patches[j].centre - patches.patches[i].centre).norm() <=
                1.5 * patches.patch_size &&
            patches.patches[j].normal.dot(patches.patches[i].normal) >= 0.5;
    CHECK(rim);
  }
  CHECK(marked > patches.count() / 2);
  CHECK(passed > 0);
  CHECK(cleared > 0);
  // The same answer from a second run (per-patch streams, any thread count).
  CHECK(classify_unreachable_patches(kernel, space, 3, 64) == all);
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

TEST_CASE(
    "the winding number's gradient comes from the net boundary alone and matches the exact "
    "sum's central differences",
    "[free_space]") {
  // An open box (a 0.4 m hole in one wall) and a closed cube inside it.
  RawMesh raw = test::box_with_hole_raw(Vec3::Zero(), Vec3::Ones(), 0.4);
  test::append(raw, test::box_raw({0.3, 0.3, 0.3}, {0.5, 0.5, 0.5}));
  const Mesh mesh = build_mesh(raw);
  const WindingGradient gradient(mesh);
  // The closed cube's edges all cancel; the hole's rim is what is left.
  std::vector<std::uint8_t> cube(mesh.triangle_count(), 0);
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) cube[t] = mesh.object_ids[t] == 1;
  CHECK(WindingGradient(mesh, cube).edge_count() == 0);
  CHECK(WindingGradient(mesh, cube).at({0.4, 0.4, 0.45}).norm() == 0.0);
  REQUIRE(gradient.edge_count() > 0);
  Rng rng = Rng::for_item(5, 12, 0);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    const Vec3 p(rng.uniform(-0.5, 1.5), rng.uniform(-0.5, 1.5), rng.uniform(-0.5, 1.5));
    const double h = 1e-5;
    Vec3 difference;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = h * Vec3::Unit(k);
      difference[k] =
          (test::winding_number(mesh, p + e) - test::winding_number(mesh, p - e)) / (2 * h);
    }
    worst =
        std::max(worst, (gradient.at(p) - difference).norm() / std::max(1.0, difference.norm()));
  }
  CHECK(worst < 1e-4);
  // The nearest rim edge: the hole's rim lies in the wall x = 1, 0.4 m square about its centre.
  double near2 = 0.0;
  gradient.at({1.0, 0.5, 0.5}, &near2);
  CHECK(std::sqrt(near2) == Approx(0.2).margin(1e-9));
}

TEST_CASE("two open sheets in an L: the rule blocks exactly where the exact winding passes 0.5",
          "[free_space]") {
  // A 1 m floor (normal +z) and a 0.5 m wall along x = 1 facing it (normal -x), both open: over
  // the floor |winding| is just under 0.5 and passes it in the corner between them. The rule
  // reads voxel by voxel there, carrying readings along the gradient of the six rim edges (the
  // shared edge cancels).
  RawMesh raw;
  raw.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 0, 0.5}, {1, 1, 0.5}};
  raw.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2}};
  const Mesh mesh = build_mesh(raw);
  REQUIRE(WindingGradient(mesh).edge_count() == 6);
  ReachableOptions o;
  o.voxel_size = 0.01;
  const double clearance = 0.02;
  const ReachableSpace space(mesh, Aabb{{-0.2, -0.2, -0.2}, {1.2, 1.2, 0.7}}, clearance, o);
  REQUIRE(space.stats().enclosed_voxels > 0);
  const SparseFreeGrid& grid = space.grid();
  std::size_t above = 0, below = 0;
  for (std::int64_t z = 0; z < grid.dims()[2]; z += 3)
    for (std::int64_t y = 0; y < grid.dims()[1]; y += 5)
      for (std::int64_t x = 0; x < grid.dims()[0]; x += 3) {
        const Vec3 c = grid.centre({x, y, z});
        if (c.z() < 0.05 || c.x() > 0.95 || c.y() < 0.1 || c.y() > 0.9)
          continue;  // near the sheets
        const double w = std::abs(test::winding_number(mesh, c));
        if (w > 0.55) {
          ++above;
          REQUIRE_FALSE(grid.voxel_reached({x, y, z}));
        } else if (w < 0.3) {
          ++below;
          INFO(c.transpose() << " w " << w << " free " << grid.voxel_free({x, y, z}));
          REQUIRE(grid.voxel_reached({x, y, z}));
        }
      }
  CHECK(above > 20);
  CHECK(below > 20);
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
  o.voxel_size = 0.005;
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
    const SparseFreeGrid& r = space.grid();
    std::size_t checked = 0;
    for (std::int64_t z = 0; z < r.dims()[2]; z += 7)
      for (std::int64_t y = 0; y < r.dims()[1]; y += 7)
        for (std::int64_t x = 0; x < r.dims()[0]; x += 7)
          if (r.voxel_reached({x, y, z}) && ++checked)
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
  CHECK(StopCondition{}.never());
  CHECK_FALSE(StopCondition::within(std::numeric_limits<double>::infinity()).expired());
  CHECK(StopCondition::within(1e-12).expired());  // below a clock tick: already passed
  CHECK(StopCondition::passed().expired());
  // The slit box (one open object), so that the winding rule has work to do.
  const Mesh mesh = build_mesh(test::box_with_hole_raw(Vec3::Zero(), Vec3::Ones(), 0.1));
  const Aabb ws{Vec3::Constant(-0.3), Vec3::Constant(1.3)};
  const Vec3 outside(1.2, 0.5, 0.5), near(1.09, 0.5, 0.5);
  SECTION("each step stops at its first check") {
    StopLatch build(StopCondition::passed());
    const SparseFreeGrid cut(mesh, ws, 0.02, 0.01, std::size_t{1} << 30, "free_space_memory",
                             &build);
    CHECK(build.hit());
    SparseFreeGrid grid(mesh, ws, 0.02, 0.01, std::size_t{1} << 30, "free_space_memory");
    std::optional<Vec3> start;
    StopLatch flood(StopCondition::passed());
    grid.flood_from_boundary(mesh.bbox.min, start, &flood);
    CHECK(flood.hit());
    grid.clear_reach();
    grid.flood_from_boundary(mesh.bbox.min, start);
    const std::size_t reached = grid.reached_voxels();
    REQUIRE(reached > 0);
    StopLatch enclosed(StopCondition::passed());
    CHECK(block_enclosed(mesh, std::nullopt, grid, &enclosed) == 0);
    CHECK(enclosed.hit());
    CHECK(grid.reached_voxels() == reached);
    // Without a deadline the same call does its work.
    CHECK(block_enclosed(mesh, std::nullopt, grid) > 0);
  }
  SECTION("the space is empty and says it timed out, with or without a start") {
    ReachableOptions o;
    o.voxel_size = 0.04;
    o.region = Aabb{Vec3::Constant(-0.1), Vec3::Constant(1.1)};  // workspace outside the grid
    const ReachableSpace full(mesh, ws, 0.03, o);
    REQUIRE(full.contains(outside));
    REQUIRE(full.contains(near));
    REQUIRE_FALSE(full.stats().timed_out);
    o.stop = StopCondition::passed();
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
