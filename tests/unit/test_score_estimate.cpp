// Estimate, then verify: sampled seen areas against brute force, the winner's exact set,
// determinism across thread counts, and the guard count against exact scoring.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "core/free_space/free_space.hpp"
#include "core/geometry/patches.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/guards/guard_selection.hpp"
#include "core/guards/score_estimate.hpp"
#include "core/guards/surface_workspace.hpp"
#include "core/parallel.hpp"
#include "tests/brute_force.hpp"
#include "tests/scenes.hpp"
#include "tests/setup.hpp"

using namespace sightline;

namespace {

// A floor with `boxes` random boxes on it (seeded): occlusion everywhere.
RawMesh random_scene(std::uint64_t seed, int boxes) {
  RawMesh raw = test::plane_raw(3.0, 0.0, 6);
  Rng rng(seed);
  for (int i = 0; i < boxes; ++i) {
    const Vec3 lo(rng.uniform(-2.5, 2.0), rng.uniform(-2.5, 2.0), 0.0);
    const Vec3 size(rng.uniform(0.2, 0.8), rng.uniform(0.2, 0.8), rng.uniform(0.3, 1.5));
    test::append(raw, test::box_raw(lo, lo + size, static_cast<std::uint32_t>(i + 1)));
  }
  return raw;
}

// A test setup with a 2 m margin and the patch areas by id.
struct Scene : test::Setup {
  std::vector<double> area;
  Scene(RawMesh raw, const SensorConstraints& s, double patch) : Setup(std::move(raw), s, patch, 2.0) {
    for (const auto& p : patches.patches) area.push_back(p.area);
  }
};

SensorConstraints sensor_60() {
  SensorConstraints s;
  s.max_incidence_deg = 60;
  return s;
}

}  // namespace

TEST_CASE("estimated seen areas are unbiased and within their stated error of brute force",
          "[guards][estimate]") {
  for (std::uint64_t scene_seed : {1u, 2u, 3u}) {
    Scene sc(random_scene(scene_seed, 8), sensor_60(), 0.05);
    PatchMask none(sc.patches.count());
    Rng views(100 + scene_seed);
    int checked = 0;
    for (int v = 0; v < 40 && checked < 6; ++v) {
      const Vec3 p(views.uniform(-3, 3), views.uniform(-3, 3), views.uniform(0.2, 3));
      if (!sc.space.is_free(p)) continue;
      std::vector<std::uint32_t> ids;
      sc.kernel.candidates_from(p, ids, &none);
      if (ids.size() < 4 * SurfaceWorkspace::kEstimateSamples) continue;
      ++checked;
      // Brute force: one single-ray test per patch in the cull set.
      double total = 0.0, exact = 0.0;
      for (auto id : ids) {
        total += sc.area[id];
        if (sc.kernel.sees(p, id)) exact += sc.area[id];
      }
      INFO("scene " << scene_seed << " view " << v << " cull set " << ids.size());
      const std::size_t m = SurfaceWorkspace::kEstimateSamples;
      double mean = 0.0, sigma = 0.0;
      const int runs = 64;
      for (int r = 0; r < runs; ++r) {
        Rng rng = Rng::for_item(7, scene_seed * 100 + static_cast<std::uint64_t>(v), static_cast<std::uint64_t>(r));
        const AreaEstimate e = estimate_seen_area(sc.kernel, p, ids, sc.area, total, m, rng);
        CHECK_FALSE(e.exact);
        CHECK(e.rays == m);
        // The stated bound: sd <= total / (2 sqrt(m)); sigma estimates it from the sample.
        CHECK(e.sigma <= total / (2.0 * std::sqrt(static_cast<double>(m))) * 1.0001);
        CHECK(std::abs(e.value - exact) <= 4.5 * e.sigma);
        mean += e.value / runs;
        sigma = std::max(sigma, e.sigma);
      }
      // Unbiased: the mean of 64 independent estimates is within 4 standard errors of the mean.
      CHECK(std::abs(mean - exact) <= 4.0 * sigma / 8.0);
    }
    CHECK(checked >= 3);
  }
}

TEST_CASE("a small cull set is cast in full: the estimate is exact", "[guards][estimate]") {
  Scene sc(random_scene(4, 3), sensor_60(), 0.5);
  PatchMask none(sc.patches.count());
  const Vec3 p(0.1, 0.2, 2.5);
  REQUIRE(sc.space.is_free(p));
  std::vector<std::uint32_t> ids, brute, exact_seen;
  sc.kernel.candidates_from(p, ids, &none);
  REQUIRE(ids.size() <= SurfaceWorkspace::kEstimateSamples);
  double total = 0.0, exact = 0.0;
  for (auto id : ids) {
    total += sc.area[id];
    if (sc.kernel.sees(p, id)) exact += sc.area[id], brute.push_back(id);
  }
  Rng rng(3);
  const AreaEstimate e = estimate_seen_area(sc.kernel, p, ids, sc.area, total,
                                            SurfaceWorkspace::kEstimateSamples, rng, &exact_seen);
  CHECK(e.exact);
  CHECK(e.sigma == 0.0);
  CHECK(e.value == Approx(exact).epsilon(1e-12));
  CHECK(exact_seen == brute);
}

TEST_CASE("choose() keeps the winner's exact visible set and beats no exact score",
          "[guards][estimate]") {
  Scene sc(random_scene(5, 10), sensor_60(), 0.05);
  const SurfaceWorkspace est(sc.kernel, sc.space, CandidateSampling::RayShooting,
                             CandidateScoring::Estimate, 11);
  const SurfaceWorkspace exact(sc.kernel, sc.space, CandidateSampling::RayShooting,
                               CandidateScoring::Exact, 11);
  PatchMask guarded(sc.patches.count());
  // Guard the area around one corner first, so the mask matters.
  for (std::uint32_t i = 0; i < sc.patches.count(); ++i)
    if (sc.patches.patches[i].centre.x() < -1.5) guarded.set(i);
  int rounds = 0;
  for (std::uint32_t target = 0; target < sc.patches.count() && rounds < 6; target += 997) {
    if (guarded.test(target)) continue;
    std::vector<Pose> cands;
    for (std::uint64_t d = 0; d < 400 && cands.size() < 30; ++d) {
      Rng rng = Rng::for_item(9, target, d);
      Pose c;
      if (est.draw(target, rng, c)) cands.push_back(c);
    }
    if (cands.size() < 10) continue;
    ++rounds;
    std::vector<std::uint32_t> seen_est, seen_exact, check;
    double score_est = 0.0, score_exact = 0.0;
    LoopCounters ce, cx;
    const std::size_t be = est.choose(cands, target, guarded, seen_est, score_est, ce);
    const std::size_t bx = exact.choose(cands, target, guarded, seen_exact, score_exact, cx);
    REQUIRE(be < cands.size());
    REQUIRE(bx < cands.size());
    // The winner's set is its exact unguarded visible set, and its score that set's area.
    sc.kernel.visible_from(cands[be].position, check, &guarded);
    CHECK(seen_est == check);
    double a = 0.0;
    for (auto id : check) a += sc.area[id];
    CHECK(score_est == Approx(a).epsilon(1e-12));
    CHECK(std::binary_search(seen_est.begin(), seen_est.end(), target));
    // Exact scoring finds the best; the verified estimate is never better, and close to it.
    CHECK(score_est <= score_exact * (1 + 1e-12));
    CHECK(score_est >= 0.9 * score_exact);
  }
  CHECK(rounds >= 4);
}

TEST_CASE("estimated scoring: same plan on 1 and 2 threads, fewer rays, about as few guards",
          "[guards][estimate][determinism]") {
  Scene sc(random_scene(6, 10), sensor_60(), 0.04);
  GuardOptions o;
  o.seed = 21;
  o.coverage_target = 0.98;
  auto run = [&](std::size_t threads, CandidateScoring scoring) {
    ThreadLimit limit(threads);
    GuardOptions oo = o;
    oo.scoring = scoring;
    return select_guards(sc.kernel, sc.space, oo);
  };
  const GuardResult a = run(1, CandidateScoring::Estimate), b = run(2, CandidateScoring::Estimate);
  // Same guards, in the same order, seeing the same patches, with the same rays cast.
  const bool same = a.guards.size() == b.guards.size() && a.covered == b.covered &&
                    a.rays == b.rays &&
                    std::equal(a.guards.begin(), a.guards.end(), b.guards.begin(),
                               [](const Guard& g, const Guard& h) {
                                 return g.position == h.position && g.seen == h.seen;
                               });
  CHECK(same);
  const GuardResult x = run(2, CandidateScoring::Exact);
  CHECK(a.rays < x.rays);
  CHECK(static_cast<double>(a.guards.size()) <= 1.15 * static_cast<double>(x.guards.size()) + 1);
  // Claimed coverage against an independent count.
  std::vector<Vec3> positions;
  for (const auto& g : a.guards) positions.push_back(g.position);
  const double brute = test::brute_force_coverage(sc.mesh, sc.rc, positions, sc.sensor);
  CHECK(brute == Approx(a.fraction()).margin(0.01));
}

namespace {

// Ten unit elements; every candidate sees all that the mask leaves open. Records whether
// choose() was ever offered element `watch` unmasked.
struct SeeAllWorkspace {
  using Candidate = int;
  std::uint32_t watch = 0;
  mutable bool offered = false;
  std::size_t element_count() const { return 10; }
  double measure(std::uint32_t) const { return 1.0; }
  double total_measure() const { return 10.0; }
  std::uint64_t stream() const { return 0; }
  bool draw(std::uint32_t target, Rng&, int& out) const {
    out = static_cast<int>(target);
    return true;
  }
  std::size_t choose(std::span<int>, std::uint32_t, const PatchMask& guarded,
                     std::vector<std::uint32_t>& seen, double& score, LoopCounters&) const {
    seen.clear();
    for (std::uint32_t id = 0; id < 10; ++id)
      if (!guarded.test(id)) seen.push_back(id);
    offered = offered || !guarded.test(watch);
    score = static_cast<double>(seen.size());
    return 0;
  }
};

}  // namespace

TEST_CASE("known unreachable elements are never offered to choose() and stay unreachable",
          "[guards][estimate]") {
  SeeAllWorkspace ws;
  ws.watch = 3;
  CoveringOptions o;
  o.known_unreachable.assign(10, 0);
  o.known_unreachable[3] = 1;
  const auto out = run_covering_loop(ws, o);
  CHECK_FALSE(ws.offered);
  REQUIRE(out.guards.size() == 1);
  CHECK(out.new_measure[0] == 9.0);
  CHECK(out.unreachable[3] == 1);
  CHECK(std::count(out.unreachable.begin(), out.unreachable.end(), 1) == 1);
  // Without the mark the same guard sees all ten.
  SeeAllWorkspace free_ws;
  free_ws.watch = 3;
  const auto all = run_covering_loop(free_ws, CoveringOptions{});
  CHECK(free_ws.offered);
  CHECK(all.new_measure[0] == 10.0);
}
