// The pair merge after the loop (core/guards/guard_merge.hpp): known answers on a square seen
// by range-limited guards, and properties of whole runs (never more guards, the target kept,
// exact visible sets, free viewpoints, the same plan on 1 and 2 threads).
#include <catch2/catch.hpp>

#include <array>
#include <cmath>

#include "core/guards/area_pick.hpp"
#include "core/guards/cover_resolve.hpp"
#include "core/guards/guard_merge.hpp"
#include "core/guards/guard_selection.hpp"
#include "core/parallel.hpp"
#include "tests/scenes.hpp"
#include "tests/setup.hpp"

using namespace sightline;

namespace {

// A finished result for guards placed by hand.
GuardResult placed(const test::Setup& st, std::initializer_list<Vec3> positions) {
  GuardResult r;
  for (const Vec3& p : positions) {
    Guard g;
    g.position = p;
    r.guards.push_back(g);
  }
  r.unreachable.assign(st.patches.count(), 0);
  finish_guards(st.kernel, false, r);
  return r;
}

}  // namespace

TEST_CASE("merge: two range-limited guards that one viewpoint can replace become one", "[merge]") {
  // The 2 x 2 square at z = 0, range 2: from (-1,0,0.1) the far corners (1,+-1) are 2.24 away,
  // so each guard misses the other side's corners, and together they see all. A viewpoint over
  // the middle (e.g. (0,0,0.5): corners 1.5 away) sees everything.
  SensorConstraints s;
  s.max_range = 2.0;
  s.max_incidence_deg = 90;
  test::Setup st(test::plane_raw(1.0), s, 0.1, 1.0);
  GuardResult r = placed(st, {{-1, 0, 0.1}, {1, 0, 0.1}});
  REQUIRE(r.covered_measure == Approx(4.0));
  REQUIRE(r.guards[0].seen.size() < st.patches.count());
  MergeOptions o;
  o.coverage_target = 1.0;
  o.draws_per_pair = 512;
  const MergeStats m = merge_guards(st.kernel, st.space, o, r);
  CHECK(m.before == 2);
  CHECK(m.merges == 1);
  REQUIRE(r.guards.size() == 1);
  CHECK(r.covered_measure == Approx(4.0));
  const Vec3 v = r.guards[0].position;
  for (const Vec3& corner : {Vec3(1, 1, 0), Vec3(1, -1, 0), Vec3(-1, 1, 0), Vec3(-1, -1, 0)})
    CHECK((corner - v).norm() < 2.0 + 0.1);  // within range of every patch near a corner
  std::vector<std::uint32_t> seen;
  st.kernel.visible_from(v, seen);
  CHECK(r.guards[0].seen == seen);
  CHECK(st.space.is_free(v));
}

TEST_CASE("merge: guards too far apart stay, and a guard fitting the slack is dropped", "[merge]") {
  // Range 0.45 from (+-0.5, 0, 0.1): two disjoint discs of about 0.6 m^2 each on a 4 m^2 square.
  SensorConstraints s;
  s.max_range = 0.45;
  s.max_incidence_deg = 90;
  test::Setup st(test::plane_raw(1.0), s, 0.05, 1.0);
  const GuardResult before = placed(st, {{-0.5, 0, 0.1}, {0.5, 0, 0.1}});
  const double disc = before.guards[0].seen_area;
  REQUIRE(disc > 0.5);
  REQUIRE(before.covered_measure == Approx(2 * disc).epsilon(0.02));
  MergeOptions o;
  o.draws_per_pair = 256;
  // Target 1: no slack, and no viewpoint is within 0.45 of both discs' patches.
  o.coverage_target = 1.0;
  GuardResult keep = before;
  const MergeStats k = merge_guards(st.kernel, st.space, o, keep);
  CHECK(k.merges == 0);
  CHECK(k.dropped == 0);
  CHECK(keep.guards.size() == 2);
  CHECK(keep.covered_measure == before.covered_measure);
  // Target 0.1 of 4 m^2: one disc is slack above it, so one guard goes, and only one.
  o.coverage_target = 0.1;
  GuardResult drop = before;
  const MergeStats d = merge_guards(st.kernel, st.space, o, drop);
  CHECK(d.dropped == 1);
  REQUIRE(drop.guards.size() == 1);
  CHECK(drop.covered_measure >= 0.1 * 4.0);
  CHECK(drop.covered_measure == Approx(drop.guards[0].seen_area));
}

TEST_CASE("relocation: three guards along a strip that two viewpoints can replace become two",
          "[merge]") {
  // The strip [-3, 3] x [-0.5, 0.5] at z = 0, range 1.7. Guards at x = -2.2, 0, 2.2 (0.1 up)
  // see it all together. No pair merges: without the middle guard the ends leave a gap; without
  // an end guard, what the two others alone saw spans about 3.6 m, more than one disc of range
  // 1.7 covers across the strip's width. Two viewpoints do (e.g. (+-1.5, 0, 0.1): every corner
  // within 1.59), and each of them must sit on its own half (no point is within 1.7 of both
  // ends). Relocation gets there: an end guard moves towards the middle, taking over what only
  // the middle guard saw, and the middle guard is dropped or merged away.
  RawMesh strip;
  strip.vertices = {{-3, -0.5, 0}, {3, -0.5, 0}, {3, 0.5, 0}, {-3, 0.5, 0}};
  strip.triangles = {{0, 1, 2}, {0, 2, 3}};
  strip.object_names = {"strip"};
  SensorConstraints s;
  s.max_range = 1.7;
  s.max_incidence_deg = 90;
  test::Setup st(strip, s, 0.1, 1.0);
  const GuardResult before = placed(st, {{-2.2, 0, 0.1}, {0, 0, 0.1}, {2.2, 0, 0.1}});
  REQUIRE(before.covered_measure == Approx(6.0));
  MergeOptions o;
  o.coverage_target = 1.0;
  o.draws_per_pair = 512;
  o.moves = false;
  o.resolve = false;
  GuardResult pairs_only = before;
  const MergeStats p = merge_guards(st.kernel, st.space, o, pairs_only);
  CHECK(p.merges == 0);
  CHECK(p.dropped == 0);
  CHECK(pairs_only.guards.size() == 3);
  o.moves = true;
  o.resolve = true;
  auto run = [&](std::size_t threads) {
    ThreadLimit limit(threads);
    GuardResult r = before;
    const MergeStats m = merge_guards(st.kernel, st.space, o, r);
    CHECK(m.moves >= 1);
    return r;
  };
  const GuardResult a = run(1), b = run(2);
  REQUIRE(a.guards.size() == 2);
  CHECK(a.covered_measure == Approx(6.0));
  CHECK(a.guards[0].position.x() * a.guards[1].position.x() < 0);  // one on each half
  for (const auto& g : a.guards) {
    std::vector<std::uint32_t> seen;
    st.kernel.visible_from(g.position, seen);
    CHECK(g.seen == seen);
    CHECK(st.space.is_free(g.position));
  }
  REQUIRE(b.guards.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) CHECK(a.guards[i].position == b.guards[i].position);
}

TEST_CASE("merge and sampled re-solve pool: no more guards, target kept, same on 1 and 2 threads",
          "[merge][determinism]") {
  SensorConstraints s;
  s.max_incidence_deg = 60;
  s.max_range = 2.5;
  test::Setup st(test::three_boxes_raw(), s, 0.05, 3.0);
  GuardOptions o;
  o.seed = 3;
  ImproveOptions no_merge;
  no_merge.merge = false;
  const GuardResult plain = select_guards(st.kernel, st.space, o, no_merge);
  auto run = [&](std::size_t threads, std::size_t pool) {
    ThreadLimit limit(threads);
    ImproveOptions p;
    p.resolve_pool = pool;
    return select_guards(st.kernel, st.space, o, p);
  };
  for (std::size_t pool : {std::size_t{0}, std::size_t{300}}) {
    const GuardResult a = run(1, pool), b = run(2, pool);
    CHECK(a.guards.size() <= plain.guards.size());
    if (pool == 0) {
      CHECK(a.merge.before == plain.guards.size());
      CHECK(a.guards.size() == a.merge.after);
    } else {
      CHECK(a.resolve.pool > plain.guards.size() + 200);  // most draws succeed
    }
    CHECK(a.fraction_of_reachable() >= o.coverage_target * (1 - 1e-9));
    for (const auto& g : a.guards) {
      std::vector<std::uint32_t> seen;
      st.kernel.visible_from(g.position, seen);
      CHECK(g.seen == seen);
      CHECK(st.space.is_free(g.position));
    }
    REQUIRE(a.guards.size() == b.guards.size());
    for (std::size_t i = 0; i < a.guards.size(); ++i)
      CHECK(a.guards[i].position == b.guards[i].position);
    CHECK(a.covered == b.covered);
  }
  // The pool's draws are free and each sees the patch it was drawn for: they see something.
  const auto pool = draw_pool(st.kernel, st.space, plain.unreachable, 50, 7, 0);
  CHECK(pool.size() >= 40);
  for (const auto& c : pool) {
    CHECK(st.space.is_free(c.position));
    CHECK(st.kernel.visible_area(c.position) > 0.0);
  }
}

TEST_CASE("area pick: zero weights are never drawn, and draws follow the weights", "[merge]") {
  // Weights 1, 0, 3 (and a trailing 0): index 1 and 3 never; 0 about a quarter of the time.
  const std::vector<double> w = {1.0, 0.0, 3.0, 0.0};
  const AreaPick pick(w);
  CHECK(pick.total() == 4.0);
  std::array<int, 4> hits{};
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    Rng rng = Rng::for_item(5, 1, static_cast<std::uint64_t>(i));
    ++hits[pick.pick(rng)];
  }
  CHECK(hits[1] == 0);
  CHECK(hits[3] == 0);
  // Binomial(20000, 1/4): standard deviation about 61; 5 sigma.
  CHECK(std::abs(hits[0] - n / 4) < 310);
  CHECK(hits[0] + hits[2] == n);
}
