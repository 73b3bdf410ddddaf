// Guard lower bounds: the witness bound and the pool LP bound against brute-force optima.
#include <catch2/catch.hpp>

#include "core/guards/cover_lp.hpp"
#include "core/guards/guard_bound.hpp"
#include "core/guards/witness_bound.hpp"
#include "core/random.hpp"
#include "tests/scenes.hpp"

using namespace sightline;

namespace {

// The smallest number of sets whose union contains every marked element (exhaustive).
std::size_t brute_force_cover(const std::vector<std::vector<std::uint32_t>>& sets,
                              const std::vector<std::uint8_t>& must) {
  const std::size_t m = sets.size();
  std::size_t best = SIZE_MAX;
  for (std::uint32_t mask = 0; mask < (1u << m); ++mask) {
    const auto k = static_cast<std::size_t>(__builtin_popcount(mask));
    if (k >= best) continue;
    std::vector<std::uint8_t> hit(must.size(), 0);
    for (std::size_t j = 0; j < m; ++j)
      if (mask >> j & 1)
        for (auto e : sets[j]) hit[e] = 1;
    bool all = true;
    for (std::size_t e = 0; e < must.size() && all; ++e) all = !must[e] || hit[e];
    if (all) best = k;
  }
  return best;
}

struct Instance {
  Mesh mesh;
  SensorConstraints sensor;
  Aabb box;
};

Instance two_boxes(double incidence) {
  RawMesh raw = test::box_raw(Vec3(0, 0, 0), Vec3(1, 1, 1));
  test::append(raw, test::box_raw(Vec3(10, 0, 0), Vec3(11, 1, 1), 0));
  Instance in{build_mesh(raw), {}, {}};
  in.sensor.max_range = 3.0;
  in.sensor.max_incidence_deg = incidence;
  in.box = in.mesh.bbox.grown(3.0);
  return in;
}

}  // namespace

TEST_CASE("witness and LP bounds never exceed the brute-force optimum of a small pool", "[bound]") {
  for (double incidence : {45.0, 60.0, 80.0}) {
    INFO("incidence " << incidence);
    const Instance in = two_boxes(incidence);
    const RayCaster caster(in.mesh);
    const PatchSet patches = make_patches(in.mesh, 0.5);
    const VisibilityKernel kernel(caster, patches, in.sensor);
    // One viewpoint 1.5 m off each face centre (it sees that face only), plus random ones.
    std::vector<Vec3> pool;
    for (double cx : {0.5, 10.5})
      for (int a = 0; a < 3; ++a)
        for (double s : {-1.0, 1.0}) {
          Vec3 p(cx, 0.5, 0.5);
          p[a] += s * 2.0;
          pool.push_back(p);
        }
    Rng rng(7);
    while (pool.size() < 16) {
      const Vec3 c = rng.uniform() < 0.5 ? Vec3(0.5, 0.5, 0.5) : Vec3(10.5, 0.5, 0.5);
      const Vec3 p = c + rng.unit_vector() * rng.uniform(1.2, 2.5);
      pool.push_back(p);
    }
    const auto sets = kernel.visible_from_each(pool);
    std::vector<std::uint8_t> must(patches.count(), 0);
    for (const auto& s : sets)
      for (auto e : s) must[e] = 1;
    const std::size_t opt = brute_force_cover(sets, must);
    // The face viewpoints alone cover everything with 12, each face needing its own: 12 is
    // optimal at 45 degrees, where no viewpoint sees two faces of a box.
    if (incidence == 45.0) CHECK(opt == 12);
    const CoverLp lp = solve_cover_lp(sets, must);
    REQUIRE(lp.solved);
    CHECK(lp.value <= static_cast<double>(opt) + 1e-6);
    CHECK(cover_lp_bound(lp) <= opt);
    // Keeping only some constraints still bounds from below.
    CHECK(solve_cover_lp(sets, must, 10).value <= lp.value + 1e-6);

    std::vector<std::uint32_t> order;
    for (std::uint32_t e = 0; e < must.size(); ++e)
      if (must[e]) order.push_back(e);
    const auto w = witness_set(in.mesh, patches, in.sensor, in.box, order);
    CHECK(w.size() <= opt);
    // Disjoint view regions need distinct pool members: the LP sees that too.
    CHECK(static_cast<double>(w.size()) <= lp.value + 1e-6);
    // The two boxes are 9 m apart with a 3 m range: at least one witness on each; a box's top
    // and bottom are never seen together either.
    CHECK(w.size() >= 4);
  }
}

TEST_CASE("LP bound: known fractional optimum of a triangle of pairs", "[bound]") {
  // Elements {0,1,2}, sets {0,1}, {1,2}, {0,2}: the LP optimum is 3/2, the integer one 2.
  const std::vector<std::vector<std::uint32_t>> sets = {{0, 1}, {1, 2}, {0, 2}};
  const std::vector<std::uint8_t> must = {1, 1, 1};
  const CoverLp lp = solve_cover_lp(sets, must);
  REQUIRE(lp.solved);
  CHECK(std::abs(lp.value - 1.5) < 1e-9);
  CHECK(cover_lp_bound(lp) == 2);
  CHECK(brute_force_cover(sets, must) == 2);
  // An element no set covers: infeasible, reported as unsolved.
  CHECK_FALSE(solve_cover_lp(sets, std::vector<std::uint8_t>{1, 1, 1, 1}).solved);
}

TEST_CASE("view regions: opposite faces are disjoint, a face and itself are not", "[bound]") {
  SensorConstraints s;
  s.max_incidence_deg = 60.0;
  Aabb box;
  box.min = Vec3(-10, -10, -10);
  box.max = Vec3(10, 10, 10);
  const Patch top{Vec3(0, 0, 1), Vec3(0, 0, 1), 0.1, 0, 0}, bottom{Vec3(0, 0, -1), Vec3(0, 0, -1), 0.1, 0, 0};
  const Patch side{Vec3(1, 0, 0), Vec3(1, 0, 0), 0.1, 0, 0};
  CHECK(view_regions_disjoint(top, 0.2, bottom, 0.2, s, box));
  CHECK_FALSE(view_regions_disjoint(top, 0.2, top, 0.2, s, box));
  // At 60 degrees one viewpoint sees both the top and a side (along (1, 0, 1)).
  CHECK_FALSE(view_regions_disjoint(top, 0.2, side, 0.2, s, box));
}

TEST_CASE("guard bound of a plan's guards is at most its guard count, within its ray budget", "[bound]") {
  const Instance in = two_boxes(45.0);
  const RayCaster caster(in.mesh);
  const PatchSet patches = make_patches(in.mesh, 0.25);
  const VisibilityKernel kernel(caster, patches, in.sensor);
  const FreeSpace space(caster, in.mesh, in.box, 0.0);
  GuardOptions go;
  go.coverage_target = 1.0;
  const GuardResult g = select_guards(kernel, space, go);
  const GuardBound b = compute_guard_bound(in.mesh, kernel, space, g);
  CHECK(b.lp_solved);
  CHECK(b.lower <= g.guards.size());
  CHECK(b.lower == std::max(b.witness, b.lp_pool));
  CHECK(b.pool >= g.guards.size());
  CHECK(b.witness >= 4);
  // The ray budget caps the extra candidates; the bound stays valid.
  GuardBoundOptions bo;
  bo.ray_budget = 0;  // the plan's guards only: their own sets, no rays
  const GuardBound none = compute_guard_bound(in.mesh, kernel, space, g, bo);
  CHECK(none.rays == 0);
  CHECK(none.pool == g.guards.size());
  CHECK(none.lower <= g.guards.size());
  bo.ray_budget = 500;
  const GuardBound some = compute_guard_bound(in.mesh, kernel, space, g, bo);
  CHECK(some.rays <= 500);
  CHECK(some.pool > g.guards.size());
  CHECK(b.pool >= some.pool);
  // A larger pool can only lower the pool LP's optimum (a superset of columns).
  CHECK(b.lp_value <= some.lp_value + 1e-6);
  CHECK(some.lp_value <= none.lp_value + 1e-6);
}
