// Guard selection: known answers, an independent brute-force coverage check, unreachable
// surface, determinism.
#include <catch2/catch.hpp>

#include "core/free_space/free_space.hpp"
#include "core/guards/greedy_guards.hpp"
#include "core/guards/guard_selection.hpp"
#include "core/parallel.hpp"
#include "core/geometry/patches.hpp"
#include "core/planner.hpp"
#include "core/geometry/ray_caster.hpp"
#include "tests/brute_force.hpp"
#include "tests/scenes.hpp"
#include "tests/setup.hpp"

using namespace sightline;

namespace {

using test::Setup;

// Index of the cube face (0..5: -x,+x,-y,+y,-z,+z) a normal points along.
int face_of(const Vec3& n) {
  int axis = 0;
  n.cwiseAbs().maxCoeff(&axis);
  return 2 * axis + (n[axis] > 0 ? 1 : 0);
}

}  // namespace

TEST_CASE("one cube with no constraints reaches 100% with few guards", "[guards]") {
  SensorConstraints s;
  s.max_incidence_deg = 90;
  Setup st(test::box_raw({0, 0, 0}, {1, 1, 1}), s, 0.1, 3.0);
  GuardOptions o;
  o.coverage_target = 1.0;
  const GuardResult r = select_guards(st.kernel, st.space, o);
  CHECK(r.fraction() == Approx(1.0));
  CHECK(r.status == CoverageStatus::Complete);
  CHECK(r.guards.size() >= 2);  // one viewpoint sees at most three faces of a cube
  CHECK(r.guards.size() <= 4);
  CHECK(r.unreachable_measure == 0.0);
  for (const auto& g : r.guards) CHECK(st.space.is_free(g.position));
}

TEST_CASE("with a 45 degree limit each cube face needs its own guard", "[guards]") {
  SensorConstraints s;
  s.max_incidence_deg = 45;
  Setup st(test::box_raw({0, 0, 0}, {1, 1, 1}), s, 0.1, 3.0);
  GuardOptions o;
  o.coverage_target = 1.0;
  const GuardResult r = select_guards(st.kernel, st.space, o);
  CHECK(r.fraction() == Approx(1.0));
  CHECK(r.guards.size() >= 6);
  // Every face is covered, and no guard sees more than a sliver of a second face.
  std::array<int, 6> guards_on_face{};
  for (const auto& g : r.guards) {
    std::array<double, 6> area{};
    for (auto id : g.seen) area[face_of(st.patches.patches[id].normal)] += st.patches.patches[id].area;
    const auto main = std::max_element(area.begin(), area.end()) - area.begin();
    ++guards_on_face[main];
    CHECK(g.seen_area - area[main] < 0.02);
  }
  for (int f = 0; f < 6; ++f) CHECK(guards_on_face[f] >= 1);
}

TEST_CASE("claimed coverage matches an independent brute-force count within 1%", "[guards]") {
  SensorConstraints s;
  s.max_incidence_deg = 45;
  s.max_range = 3.0;
  RawMesh raw = test::box_raw({0, 0, 0}, {1, 1, 1});
  test::append(raw, test::box_raw({2, 0.5, 0}, {3, 1.5, 1}));
  test::append(raw, test::box_raw({0.5, 2.5, 0}, {1.5, 3.5, 2}));
  Setup st(std::move(raw), s, 0.05, 3.0);
  for (double target : {0.9, 0.99}) {
    GuardOptions o;
    o.coverage_target = target;
    o.seed = 5;
    const GuardResult r = select_guards(st.kernel, st.space, o);
    CHECK(r.fraction() >= target - 1e-9);
    const double brute = test::brute_force_coverage(st.mesh, st.rc, st.positions(r), s);
    CHECK(brute == Approx(r.fraction()).margin(0.01));
  }
}

TEST_CASE("a face pressed flat against another is reported unreachable, not looped on",
          "[guards]") {
  SensorConstraints s;
  s.max_incidence_deg = 60;
  RawMesh raw = test::box_raw({0, 0, 0}, {1, 1, 1});
  test::append(raw, test::box_raw({1, 0, 0}, {2, 1, 1}));
  Setup st(std::move(raw), s, 0.1, 2.0);
  REQUIRE(st.mesh.object_closed == std::vector<std::uint8_t>{1, 1});
  GuardOptions o;
  o.coverage_target = 1.0;
  const GuardResult r = select_guards(st.kernel, st.space, o);
  // The two touching unit faces (area 2 of 12) can be seen from nowhere.
  CHECK(r.unreachable_measure == Approx(2.0).epsilon(0.01));
  CHECK(r.fraction_of_reachable() == Approx(1.0));
  CHECK(r.status == CoverageStatus::Partial);
}

TEST_CASE("the inside of a sealed box inspected from outside is unreachable", "[guards]") {
  SensorConstraints s;
  s.max_incidence_deg = 80;
  s.two_sided = true;
  Setup st(test::box_raw({0, 0, 0}, {1, 1, 1}), s, 0.1, 2.0);
  GuardOptions o;
  o.coverage_target = 1.0;
  const GuardResult r = select_guards(st.kernel, st.space, o);
  // Two-sided patches: the outer side is coverable; the inner side only from inside the solid.
  CHECK(r.fraction() == Approx(1.0));  // one-sided area accounting: a patch is seen from a side
  for (const auto& g : r.guards) CHECK_FALSE(st.space.inside_solid(g.position));
}

TEST_CASE("the same seed gives the same plan on 1 and 2 threads", "[guards][determinism]") {
  SensorConstraints s;
  s.max_incidence_deg = 45;
  s.max_range = 3.0;
  RawMesh raw = test::box_raw({0, 0, 0}, {1, 1, 1});
  test::append(raw, test::box_raw({2, 0.5, 0}, {3, 1.5, 1}));
  Setup st(std::move(raw), s, 0.05, 3.0);
  GuardOptions o;
  o.seed = 42;
  auto run = [&](std::size_t threads) {
    ThreadLimit limit(threads);
    return select_guards(st.kernel, st.space, o);
  };
  const GuardResult a = run(1), b = run(2), c = run(2);
  REQUIRE(a.guards.size() == b.guards.size());
  for (std::size_t i = 0; i < a.guards.size(); ++i) {
    CHECK(a.guards[i].position == b.guards[i].position);
    CHECK(a.guards[i].seen == b.guards[i].seen);
  }
  CHECK(a.covered == b.covered);
  CHECK(b.covered == c.covered);
  o.seed = 43;
  const GuardResult d = select_guards(st.kernel, st.space, o);
  CHECK(d.guards.front().position != a.guards.front().position);
}

TEST_CASE("ray-shooting candidates see surface behind a narrow gap", "[guards]") {
  // A floor under a slab with a narrow slot: the floor under the slot is visible only through it.
  SensorConstraints s;
  s.max_incidence_deg = 30;
  RawMesh raw = test::plane_raw(2.0, 0.0, 4);
  test::append(raw, test::box_raw({-2, -2, 0.5}, {-0.05, 2, 0.6}));
  test::append(raw, test::box_raw({0.05, -2, 0.5}, {2, 2, 0.6}));
  Setup st(std::move(raw), s, 0.05, 3.0);
  // The floor patch nearest the slot's middle (well inside the 10 cm slot's shadow).
  std::uint32_t target = UINT32_MAX;
  double nearest = kInf;
  for (std::uint32_t i = 0; i < st.patches.count(); ++i) {
    const Patch& p = st.patches.patches[i];
    if (p.centre.z() < 0.01 && p.centre.norm() < nearest) nearest = p.centre.norm(), target = i;
  }
  REQUIRE(target != UINT32_MAX);
  REQUIRE(std::abs(st.patches.patches[target].centre.x()) < 0.03);
  int shooting_ok = 0, rejection_ok = 0;
  for (std::uint64_t i = 0; i < 200; ++i) {
    Vec3 c;
    Rng r1 = Rng::for_item(1, 0, i), r2 = Rng::for_item(1, 0, i);
    if (draw_candidate(st.kernel, st.space, target, CandidateSampling::RayShooting, r1, c)) {
      ++shooting_ok;
      CHECK(st.kernel.sees(c, target));
    }
    if (draw_candidate(st.kernel, st.space, target, CandidateSampling::Rejection, r2, c)) ++rejection_ok;
  }
  CHECK(shooting_ok > 4 * std::max(rejection_ok, 1));
}

TEST_CASE("greedy set cover over a grid pool reaches the target too", "[guards][greedy]") {
  SensorConstraints s;
  s.max_incidence_deg = 45;
  s.max_range = 3.0;
  Setup st(test::box_raw({0, 0, 0}, {1, 1, 1}), s, 0.1, 3.0);
  GreedyOptions o;
  o.pool_size = 3000;
  const GuardResult r = select_guards_greedy(st.kernel, st.space, o);
  CHECK(r.fraction_of_reachable() >= 0.99 - 1e-9);
  CHECK(r.guards.size() >= 6);
  const double brute = test::brute_force_coverage(st.mesh, st.rc, st.positions(r), s);
  CHECK(brute == Approx(r.fraction()).margin(0.01));
}

TEST_CASE("pruning drops guards whose patches others see", "[guards]") {
  SensorConstraints s;
  s.max_incidence_deg = 90;
  Setup st(test::box_raw({0, 0, 0}, {1, 1, 1}), s, 0.25, 3.0);
  GuardResult r;
  // Two copies of the same viewpoint plus the opposite corner: one copy is redundant.
  for (const Vec3& p : {Vec3(2, 2, 2), Vec3(2, 2, 2), Vec3(-1, -1, -1)}) {
    Guard g;
    g.position = p;
    r.guards.push_back(g);
  }
  finish_guards(st.kernel, true, r);
  CHECK(r.pruned == 1);
  CHECK(r.guards.size() == 2);
  CHECK(r.fraction() == Approx(1.0));
  double sum_new = 0;
  for (const auto& g : r.guards) sum_new += g.new_area;
  CHECK(sum_new == Approx(r.covered_measure));
}

TEST_CASE("bad guard parameters are rejected with the flag's name", "[guards]") {
  GuardOptions o;
  o.coverage_target = 1.5;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("invalid coverage:"));
  o.coverage_target = 0.0;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("invalid coverage:"));
  o = {};
  o.candidates = 0;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("invalid candidates:"));
  SensorConstraints s;
  s.max_range = -1;
  CHECK_THROWS_WITH(s.validate(), Catch::Contains("invalid max_range:"));
  s = {};
  s.max_incidence_deg = 0;
  CHECK_THROWS_WITH(s.validate(), Catch::Contains("invalid max_incidence:"));
  s.max_incidence_deg = std::nan("");
  CHECK_THROWS_WITH(s.validate(), Catch::Contains("invalid max_incidence:"));
}
