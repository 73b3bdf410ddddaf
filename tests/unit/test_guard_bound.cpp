// Guard lower bounds: the witness, fractional witness and pool LP bounds against brute-force
// optima, and the fractional bound's certificate against dense sampling.
#include <catch2/catch.hpp>

#include "core/guards/cover_lp.hpp"
#include "core/guards/fractional_witness.hpp"
#include "core/guards/guard_bound.hpp"
#include "core/guards/maximal_rows.hpp"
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
  CHECK(b.pool_lp_solved);
  CHECK(b.lower <= g.guards.size());
  // The gap's bound is the any-placement one; the pool LP never enters it.
  CHECK(b.lower == std::max(b.witness, b.fractional.bound));
  CHECK(b.method == (b.fractional.bound > b.witness ? "fractional_witness" : "witness"));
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
  CHECK(b.pool_lp_value <= some.pool_lp_value + 1e-6);
  CHECK(some.pool_lp_value <= none.pool_lp_value + 1e-6);
}

namespace {

// K unit cubes 10 m apart along x, range 3: no viewpoint sees two cubes.
Instance separated_cubes(int k, double incidence) {
  RawMesh raw = test::box_raw(Vec3(0, 0, 0), Vec3(1, 1, 1));
  for (int i = 1; i < k; ++i)
    test::append(raw, test::box_raw(Vec3(10.0 * i, 0, 0), Vec3(10.0 * i + 1, 1, 1), 0));
  Instance in{build_mesh(raw), {}, {}};
  in.sensor.max_range = 3.0;
  in.sensor.max_incidence_deg = incidence;
  in.box = in.mesh.bbox.grown(3.0);
  return in;
}

std::vector<std::uint32_t> all_ids(const PatchSet& patches) {
  std::vector<std::uint32_t> ids(patches.count());
  for (std::uint32_t i = 0; i < ids.size(); ++i) ids[i] = i;
  return ids;
}

}  // namespace

TEST_CASE("view enclosure holds every viewpoint the kernel counts, and a ball holds its points",
          "[bound]") {
  const Instance in = separated_cubes(1, 60.0);
  const RayCaster caster(in.mesh);
  const PatchSet patches = make_patches(in.mesh, 0.25);
  const VisibilityKernel kernel(caster, patches, in.sensor);
  Rng rng(3);
  std::size_t inside = 0;
  for (int t = 0; t < 20'000; ++t) {
    const auto id = static_cast<std::uint32_t>(rng.below(patches.count()));
    const ViewEnclosure e =
        view_enclosure(patches.patches[id], in.sensor, 1e-5 * in.box.diagonal());
    Vec3 v;
    for (int a = 0; a < 3; ++a) v[a] = rng.uniform(in.box.min[a], in.box.max[a]);
    if (kernel.within_constraints(id, v)) {
      ++inside;
      CHECK(may_see(e, v, 0.0));
    }
    // A ball that holds a point the enclosure admits is never ruled out.
    const double r = rng.uniform(0.0, 1.0);
    const Vec3 q = v + r * rng.uniform() * rng.unit_vector();
    if (may_see(e, q, 0.0)) CHECK(may_see(e, v, r));
  }
  CHECK(inside > 500);  // the check above ran
}

TEST_CASE("fractional witness bound reaches the optimum of separated cubes at 45 degrees",
          "[bound]") {
  // At 45 degrees no viewpoint sees patches of two faces of a cube (adjacent faces meet at
  // exactly 45 from the diagonal, and patch centres lie inside the faces), and a viewpoint
  // 1.5 m off a face's centre sees that whole face: the optimum is 6 per cube, and the LP's
  // optimum too (one unit weight per face). The bound must reach it.
  for (int k : {1, 2, 3}) {
    INFO(k << " cubes");
    const Instance in = separated_cubes(k, 45.0);
    const PatchSet patches = make_patches(in.mesh, 0.25);
    const auto ids = all_ids(patches);
    FractionalWitnessOptions every;  // all 96 patches a cube as witnesses (default: 200 at most)
    every.max_witnesses = ids.size();
    const FractionalWitness f = fractional_witness_bound(patches, ids, in.sensor, in.box, every);
    CHECK(f.bound == static_cast<std::size_t>(6 * k));
    CHECK(f.sum <= 6.0 * k + 1e-6);
    CHECK(f.boxes > 0);
    CHECK(f.witnesses >= static_cast<std::size_t>(6 * k));
  }
}

TEST_CASE(
    "fractional witness bound: at most the optimum, and its certificate holds on dense "
    "samples under the enclosure and the real visibility",
    "[bound]") {
  for (double incidence : {45.0, 60.0, 80.0}) {
    INFO("incidence " << incidence);
    const Instance in = separated_cubes(2, incidence);
    const RayCaster caster(in.mesh);
    const PatchSet patches = make_patches(in.mesh, 0.25);
    const VisibilityKernel kernel(caster, patches, in.sensor);
    const FreeSpace space(caster, in.mesh, in.box, 0.0);
    GuardOptions go;
    go.coverage_target = 1.0;
    go.candidates = 60;
    const GuardResult g = select_guards(kernel, space, go);
    REQUIRE(g.fraction() > 0.999);
    const auto ids = all_ids(patches);
    const FractionalWitness f = fractional_witness_bound(patches, ids, in.sensor, in.box);
    // Any cover, the plan's included, has at least `bound` guards.
    CHECK(f.bound <= g.guards.size());
    CHECK(f.bound >= 4);  // each cube's top and bottom at least
    REQUIRE(f.ids.size() == f.weights.size());
    std::vector<ViewEnclosure> enc;
    for (auto id : f.ids)
      enc.push_back(view_enclosure(patches.patches[id], in.sensor, 1e-5 * in.box.diagonal()));
    double sum = 0.0;
    for (double w : f.weights) sum += w;
    CHECK(std::abs(sum - f.sum) < 1e-9 * (1.0 + sum));
    // Dense sampling of the workspace: random points and, heavier, points in the witnesses'
    // view regions (where weight piles up).
    Rng rng(11);
    double worst_enclosure = 0.0, worst_real = 0.0;
    for (int t = 0; t < 60'000; ++t) {
      Vec3 v;
      if (t % 2 == 0) {
        for (int a = 0; a < 3; ++a) v[a] = rng.uniform(in.box.min[a], in.box.max[a]);
      } else {
        const std::size_t w = rng.below(f.ids.size());
        v = patches.patches[f.ids[w]].centre + rng.uniform(0.0, 3.0) * rng.unit_vector();
        if (!in.box.contains(v)) continue;
      }
      double by_enclosure = 0.0, by_kernel = 0.0;
      for (std::size_t i = 0; i < f.ids.size(); ++i) {
        if (may_see(enc[i], v, 0.0)) by_enclosure += f.weights[i];
        if (kernel.sees(v, f.ids[i])) by_kernel += f.weights[i];
      }
      worst_enclosure = std::max(worst_enclosure, by_enclosure);
      worst_real = std::max(worst_real, by_kernel);
    }
    CHECK(worst_enclosure <= 1.0 + 1e-9);
    CHECK(worst_real <= worst_enclosure + 1e-12);
    CHECK(worst_real > 0.5);  // the sampling reached the witnesses
  }
}

TEST_CASE("certify_weights finds an overweight point and scales by at most its excess", "[bound]") {
  // Two patches facing up side by side: a point above both sees both, weight 2.
  SensorConstraints s;
  s.max_range = 2.0;
  s.max_incidence_deg = 60.0;
  Aabb box;
  box.min = Vec3(-3, -3, -3);
  box.max = Vec3(3, 3, 3);
  const Patch a{Vec3(0, 0, 0), Vec3(0, 0, 1), 0.01, 0, 0},
      b{Vec3(0.5, 0, 0), Vec3(0, 0, 1), 0.01, 0, 0};
  const Patch c{Vec3(0, 0, -0.1), Vec3(0, 0, -1), 0.01, 0, 0};  // faces down: never with a or b
  const std::vector<ViewEnclosure> enc{view_enclosure(a, s, 1e-6), view_enclosure(b, s, 1e-6),
                                       view_enclosure(c, s, 1e-6)};
  const std::vector<double> w{1.0, 1.0, 1.0};
  const WeightCertificate cert = certify_weights(enc, w, box, 0.01, 200'000, 10);
  // Some point sees a and b (weight 2); no ball of the search can see more than all three,
  // and c is never seen with them, so the largest uncertified weight is 2 (small boxes at the
  // overlap) and at least 2.
  CHECK(cert.max_weight >= 2.0 - 1e-12);
  CHECK(cert.max_weight <= 2.0 + 1e-12);
  CHECK(cert.uncertified > 0);
  REQUIRE_FALSE(cert.heavy.empty());
  // Halved weights certify everywhere.
  const std::vector<double> half{0.5, 0.5, 1.0};
  const WeightCertificate ok = certify_weights(enc, half, box, 0.01, 200'000, 10);
  CHECK(ok.max_weight == 0.0);
  CHECK(ok.uncertified == 0);
}

TEST_CASE("fractional witness bound: a work budget stops it, still valid, the same each run",
          "[bound]") {
  // Two cubes 10 m apart at 45 degrees: the optimum is 12 (6 a cube). With no budget the
  // bound reaches it; a budget too small for one full certification stops it early
  // (out_of_work), below the optimum, never above; it counts what it spent, and since the
  // budget is counted, not timed, two runs agree exactly.
  const Instance in = separated_cubes(2, 45.0);
  const PatchSet patches = make_patches(in.mesh, 0.25);
  const auto ids = all_ids(patches);
  const FractionalWitness full = fractional_witness_bound(patches, ids, in.sensor, in.box);
  CHECK(full.bound == 12);
  CHECK_FALSE(full.out_of_work);
  CHECK(full.work > 0);
  FractionalWitnessOptions small;
  small.work = full.work / 20;
  const FractionalWitness a = fractional_witness_bound(patches, ids, in.sensor, in.box, small);
  const FractionalWitness b = fractional_witness_bound(patches, ids, in.sensor, in.box, small);
  CHECK(a.out_of_work);
  CHECK(a.bound <= 12);
  CHECK(a.work < full.work);
  CHECK(a.sum == b.sum);
  CHECK(a.work == b.work);
  CHECK(a.boxes == b.boxes);
  CHECK(a.weights == b.weights);
}

TEST_CASE("maximal rows: the packing LP's feasible set and integer optimum are unchanged",
          "[bound]") {
  // Random rows over 10 columns, with many nested ones. Every 0/1 weight vector must be
  // feasible under the kept rows exactly when it is under all rows (exhaustive over 2^10), so
  // the brute-force optimum is the same; no kept row lies inside another, each dropped one
  // inside a kept one.
  constexpr std::uint32_t kColumns = 10;
  Rng rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::uint32_t> masks;
    for (int r = 0; r < 40; ++r) {
      const auto mask = static_cast<std::uint32_t>(rng.below(1u << kColumns)) &
                        static_cast<std::uint32_t>(rng.below(1u << kColumns));
      if (__builtin_popcount(mask) >= 2 &&
          std::find(masks.begin(), masks.end(), mask) == masks.end())
        masks.push_back(mask);
    }
    MaximalRows maximal(kColumns);
    const std::size_t half = masks.size() / 2;  // in two batches, as the LP's rounds add rows
    for (std::size_t r = 0; r < masks.size(); ++r) {
      std::vector<std::uint32_t> row;
      for (std::uint32_t c = 0; c < kColumns; ++c)
        if (masks[r] >> c & 1) row.push_back(c);
      maximal.offer(r, row);
      if (r + 1 == half) maximal.compact();
    }
    maximal.compact();
    std::vector<std::uint32_t> kept;
    for (const auto& e : maximal.entries()) kept.push_back(masks[e.id]);
    for (std::uint32_t a : kept)
      for (std::uint32_t b : kept) CHECK((a == b || (a & ~b) != 0));
    for (std::uint32_t a : masks)
      CHECK(std::any_of(kept.begin(), kept.end(), [&](std::uint32_t b) { return (a & ~b) == 0; }));
    auto feasible = [](const std::vector<std::uint32_t>& rows, std::uint32_t y) {
      return std::all_of(rows.begin(), rows.end(),
                         [&](std::uint32_t r) { return __builtin_popcount(r & y) <= 1; });
    };
    int differ = 0, best_all = 0, best_kept = 0;
    for (std::uint32_t y = 0; y < (1u << kColumns); ++y) {
      const bool a = feasible(masks, y), k = feasible(kept, y);
      differ += a != k;
      if (a) best_all = std::max(best_all, __builtin_popcount(y));
      if (k) best_kept = std::max(best_kept, __builtin_popcount(y));
    }
    CHECK(differ == 0);
    CHECK(best_kept == best_all);
    CHECK(kept.size() < masks.size());  // the instance has nested rows
  }
}
