// Greedy set cover (known answers) and the cover re-solve over the loop's runners-up
// (properties: never more guards, target kept, exact visible sets, thread-independent).
#include <catch2/catch.hpp>

#include "core/guards/cover_resolve.hpp"
#include "core/guards/guard_selection.hpp"
#include "core/guards/set_cover.hpp"
#include "core/parallel.hpp"
#include "tests/scenes.hpp"
#include "tests/setup.hpp"

using namespace sightline;

TEST_CASE("greedy set cover: takes the largest gain first and stops at the target", "[cover]") {
  // Elements 0..5 of measure 1; the greedy trap {0,1,2,3} then {4}, {5}: three sets.
  const std::vector<std::vector<std::uint32_t>> sets = {{0, 1, 4}, {2, 3, 5}, {0, 1, 2, 3}, {4}, {5}};
  const std::vector<double> m(6, 1.0);
  const SetCoverResult all = greedy_set_cover(sets, m, 6.0);
  REQUIRE(all.chosen.size() == 3);
  CHECK(all.chosen[0] == 2);
  CHECK(all.gain == std::vector<double>{4.0, 1.0, 1.0});
  CHECK(all.covered == 6.0);
  // Stop once 4 is covered: one set.
  CHECK(greedy_set_cover(sets, m, 4.0).chosen.size() == 1);
  // Weighted: element 5 weighs 10, so {2,3,5} goes first.
  std::vector<double> w = m;
  w[5] = 10.0;
  CHECK(greedy_set_cover(sets, w, 15.0).chosen.front() == 1);
  // A limit stops it and says so.
  const SetCoverResult one = greedy_set_cover(sets, m, 6.0, [](std::size_t t) { return t < 1; });
  CHECK(one.chosen.size() == 1);
  CHECK(one.stopped);
}

TEST_CASE("greedy irredundant cover: the greedy trap's big set is pruned, two sets remain",
          "[cover]") {
  // Greedy takes {0,1,2,3}, then {2,3,5} and {0,1,4} (the lazy heap re-checks the stale gain
  // of {0,1,4} first and takes the other at equal gain); those two see every element of the
  // first again, so pruning (least gain first) drops it: the optimum, in the order taken.
  const std::vector<std::vector<std::uint32_t>> sets = {
      {0, 1, 4}, {2, 3, 5}, {0, 1, 2, 3}, {4}, {5}};
  const std::vector<double> m(6, 1.0);
  const SetCoverResult c = greedy_irredundant_cover(sets, m, 6.0);
  CHECK(c.chosen == std::vector<std::size_t>{1, 0});
  CHECK(c.gain == std::vector<double>{1.0, 1.0});
  CHECK(c.covered == 6.0);
  // Nothing to prune when greedy's sets are all needed.
  CHECK(greedy_irredundant_cover(sets, m, 4.0).chosen == std::vector<std::size_t>{2});
}

TEST_CASE("cover re-solve: no more guards, the target kept, exact sets, same on 1 and 2 threads",
          "[cover][determinism]") {
  SensorConstraints s;
  s.max_incidence_deg = 60;
  s.max_range = 2.5;
  test::Setup st(test::three_boxes_raw(), s, 0.05, 3.0);
  GuardOptions o;
  o.seed = 5;
  ImproveOptions im;
  im.merge = false;  // the re-solve alone (the merge after it is tested in test_guard_merge)
  const GuardResult plain = select_guards(st.kernel, st.space, o, im);
  im.resolve = true;
  auto run = [&](std::size_t threads) {
    ThreadLimit limit(threads);
    return select_guards(st.kernel, st.space, o, im);
  };
  const GuardResult a = run(1), b = run(2);
  REQUIRE(a.resolve.pool > a.resolve.before);  // runners-up were kept
  CHECK(a.resolve.before == plain.guards.size());
  CHECK(a.guards.size() == (a.resolve.used ? a.resolve.after : plain.guards.size()));
  CHECK(a.guards.size() <= plain.guards.size());
  CHECK(a.fraction() >= o.coverage_target * (1 - 1e-9));
  for (const auto& g : a.guards) {
    std::vector<std::uint32_t> seen;
    st.kernel.visible_from(g.position, seen);
    CHECK(g.seen == seen);
    CHECK(st.space.is_free(g.position));
  }
  REQUIRE(a.guards.size() == b.guards.size());
  for (std::size_t i = 0; i < a.guards.size(); ++i) CHECK(a.guards[i].position == b.guards[i].position);
  CHECK(a.covered == b.covered);
}

TEST_CASE("cover re-solve: never below the optimum (six faces at 45 degrees need six)",
          "[cover]") {
  SensorConstraints s;
  s.max_incidence_deg = 45;
  test::Setup st(test::box_raw({0, 0, 0}, {1, 1, 1}), s, 0.25, 3.0);
  GuardOptions o;
  o.coverage_target = 1.0;
  const GuardResult plain = select_guards(st.kernel, st.space, o);
  ImproveOptions im;
  im.resolve = true;
  const GuardResult r = select_guards(st.kernel, st.space, o, im);
  CHECK(r.fraction() == Approx(1.0));
  CHECK(r.guards.size() >= 6);
  CHECK(r.guards.size() <= plain.guards.size());
  CHECK(r.resolve.used == (r.guards.size() < plain.guards.size()));
}
