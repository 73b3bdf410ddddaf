// Splitting a tour into sorties (core/route/sorties, path_graph, flight_time): known answers
// on analytic layouts, the dynamic programme against every cut set, and the limits checked by
// recomputing each sortie from scratch.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/route/flight_time.hpp"
#include "core/route/path_graph.hpp"
#include "core/route/sorties.hpp"

using namespace sightline;

namespace {

// Costs from a symmetric stop-to-stop matrix (seconds), the way out and back per stop, and
// waypoints per leg.
SortieCosts make_costs(std::size_t n, double hold,
                       const std::function<double(std::size_t, std::size_t)>& leg,
                       const std::function<std::uint32_t(std::size_t, std::size_t)>& wp) {
  SortieCosts c;
  c.n = n;
  c.hold_s = hold;
  c.leg_s.assign((n + 1) * (n + 1), 0.0);
  c.leg_wp.assign((n + 1) * (n + 1), 0);
  for (std::size_t a = 0; a <= n; ++a) {
    for (std::size_t b = 0; b <= n; ++b) {
      if (a == b) continue;
      c.leg_s[a * (n + 1) + b] = leg(a, b);
      c.leg_wp[a * (n + 1) + b] = wp(a, b);
    }
  }
  return c;
}

// Recomputed from the costs' matrices directly, stop by stop.
double brute_time(const SortieCosts& c, const std::vector<std::size_t>& stops) {
  double t = 0.0;
  std::size_t prev = c.n;
  for (std::size_t s : stops) {
    t += c.leg_s[prev * (c.n + 1) + s] + c.hold_s;
    prev = s;
  }
  return t + c.leg_s[prev * (c.n + 1) + c.n];
}
std::size_t brute_wp(const SortieCosts& c, const std::vector<std::size_t>& stops) {
  std::size_t w = 0, prev = c.n;
  for (std::size_t s : stops) {
    w += c.leg_wp[prev * (c.n + 1) + s];
    prev = s;
  }
  return w + c.leg_wp[prev * (c.n + 1) + c.n];
}

// Every stop exactly once, every sortie within the limits, totals as reported.
void check_split(const SortieCosts& c, const SortieLimits& l, const SortieSplit& s) {
  REQUIRE(s.status == SplitStatus::Ok);
  std::vector<int> seen(c.n, 0);
  double total = 0.0;
  for (const Sortie& r : s.sorties) {
    REQUIRE_FALSE(r.stops.empty());
    for (std::size_t x : r.stops) ++seen[x];
    const double t = brute_time(c, r.stops);
    CHECK(t <= l.budget_s() + 1e-9);
    CHECK(r.time_s == Approx(t).margin(1e-9));
    if (l.max_waypoints > 0) CHECK(brute_wp(c, r.stops) <= l.max_waypoints);
    total += t;
  }
  for (int k : seen) CHECK(k == 1);
  CHECK(s.total_s == Approx(total).margin(1e-9));
}

// Stops on a circle of radius R around home, d apart along the arc the path follows: a sortie
// of k consecutive stops takes 2R/v + (k-1)d/v + k*hold.
SortieCosts circle(std::size_t n, double R, double d, double hold) {
  return make_costs(
      n, hold,
      [=](std::size_t a, std::size_t b) {
        if (a == n || b == n) return R;
        return d * std::abs(static_cast<double>(a) - static_cast<double>(b));
      },
      [](std::size_t, std::size_t) { return 1u; });
}

}  // namespace

TEST_CASE("flight-time model: climb, out, legs, holds and the straight way back", "[sorties]") {
  FlightModel m{2.0, 3.0, -1.0};
  const Vec3 home(0, 0, 0);
  const std::vector<Vec3> wps{{3, 4, 10}, {3, 4, 20}, {0, 0, 20}};
  // climb 10, 5 across, 10 up, 5 back across, 20 straight down: 50 m at 2 m/s, 2 photos * 3 s.
  CHECK(sortie_length_m(home, wps, m) == Approx(10 + 5 + 10 + 5 + 20));
  CHECK(sortie_flight_time_s(home, wps, 2, m) == Approx(25 + 6));
  // A first waypoint lower than 2 m still climbs 2 m; a given takeoff altitude wins.
  CHECK(takeoff_height(home, Vec3(0, 0, 0.5), m) == 2.0);
  m.takeoff_alt = 7.0;
  CHECK(takeoff_height(home, Vec3(0, 0, 30), m) == 7.0);
}

TEST_CASE("path graph: a path back through a point is a junction, walks stay on the path",
          "[sorties]") {
  // A -> B -> C -> B -> D: B is one node; from C to D the walk is C, B, D.
  const std::vector<Vec3> path{{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {1, 0, 0}, {3, 0, 0}};
  PathGraph g(path);
  REQUIRE(g.node_count() == 4);
  CHECK(g.node_of_point(1) == g.node_of_point(3));
  const std::vector<std::size_t> sources{g.node_of_point(2), g.node_of_point(0)};
  g.solve_from(sources);
  CHECK(g.distance(0, g.node_of_point(4)) == Approx(4.0));
  CHECK(g.distance(1, g.node_of_point(4)) == Approx(3.0));  // A, B, D: not through C
  const auto w = g.walk(0, g.node_of_point(4));
  REQUIRE(w.size() == 3);
  CHECK(w[1] == g.node_of_point(1));
  CHECK(g.hops(0, g.node_of_point(4)) == 2);
  CHECK(g.hops(1, g.node_of_point(0)) == 0);
}

TEST_CASE("photos on a circle: a limit that fits exactly k per sortie gives ceil(n / k) sorties",
          "[sorties]") {
  const double R = 20, d = 1, hold = 2;
  for (std::size_t k : {1u, 3u, 4u}) {
    for (std::size_t n : {12u, 13u}) {
      const SortieCosts c = circle(n, R, d, hold);
      SortieLimits l;
      l.reserve = 0.25;
      const double fits_k = 2 * R + static_cast<double>(k - 1) * d + static_cast<double>(k) * hold;
      l.max_flight_time_s = fits_k / (1 - l.reserve);
      std::vector<std::size_t> order(n);
      for (std::size_t i = 0; i < n; ++i) order[i] = i;
      const SortieSplit s = split_into_sorties(c, l, order);
      INFO("k " << k << " n " << n);
      check_split(c, l, s);
      const std::size_t m = (n + k - 1) / k;
      CHECK(s.sorties.size() == m);
      // Each sortie pays 2R once and d between its consecutive stops.
      CHECK(s.total_s == Approx(static_cast<double>(m) * 2 * R + static_cast<double>(n - m) * d +
                                static_cast<double>(n) * hold));
      const SortieSplit naive = naive_cut(c, l, order);
      check_split(c, l, naive);
      CHECK(naive.sorties.size() == m);
      for (const Sortie& r : s.sorties) CHECK(r.stops.size() <= k);
    }
  }
}

TEST_CASE("the optimal split equals the best of every cut set of the order", "[sorties]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(0.0, 30.0);
  for (int trial = 0; trial < 30; ++trial) {
    const std::size_t n = 3 + static_cast<std::size_t>(trial % 8);
    std::vector<Vec3> p(n + 1, Vec3::Zero());  // p[n] = home at the origin
    for (std::size_t i = 0; i < n; ++i) p[i] = Vec3(coord(rng), coord(rng), 0);
    const SortieCosts c = make_costs(
        n, 1.5, [&](std::size_t a, std::size_t b) { return (p[a] - p[b]).norm(); },
        [&](std::size_t a, std::size_t b) { return 1u + static_cast<std::uint32_t>((a + b) % 3); });
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    SortieLimits l;
    l.reserve = 0.0;
    double far = 0.0;
    for (std::size_t i = 0; i < n; ++i) far = std::max(far, brute_time(c, {i}));
    l.max_flight_time_s = far * (1.2 + 0.2 * (trial % 4));
    if (trial % 3 == 0) l.max_waypoints = 9;
    bool feasible = true;
    for (std::size_t i = 0; i < n; ++i)
      feasible = feasible && (l.max_waypoints == 0 || brute_wp(c, {i}) <= l.max_waypoints);
    if (!feasible) continue;
    // Every subset of the n - 1 gaps as cuts.
    double best = kInf;
    for (std::uint32_t mask = 0; mask < (1u << (n - 1)); ++mask) {
      double total = 0.0;
      bool ok = true;
      std::vector<std::size_t> run{order[0]};
      for (std::size_t i = 1; i <= n && ok; ++i) {
        if (i == n || (mask >> (i - 1) & 1u)) {
          const double t = brute_time(c, run);
          ok = t <= l.budget_s() && (l.max_waypoints == 0 || brute_wp(c, run) <= l.max_waypoints);
          total += t;
          run.clear();
        }
        if (i < n) run.push_back(order[i]);
      }
      if (ok) best = std::min(best, total);
    }
    INFO("trial " << trial);
    const SortieSplit s = optimal_split(c, l, order);
    check_split(c, l, s);
    CHECK(s.total_s == Approx(best).margin(1e-9));
    // Local search only lowers it and keeps every stop once, within the limits.
    const SortieSplit better = improve_sorties(c, l, s);
    check_split(c, l, better);
    CHECK(better.total_s <= s.total_s + 1e-9);
    // The naive cut is never better than the optimal split of the same order.
    const SortieSplit naive = naive_cut(c, l, order);
    check_split(c, l, naive);
    CHECK(naive.total_s >= s.total_s - 1e-9);
    // The reference: no split of this order in whole runs is below it.
    CHECK(split_reference(c, l, order).lower_s <= s.total_s + 1e-9);
  }
}

TEST_CASE("local search regroups an order that zig-zags between two clusters", "[sorties]") {
  // Stops alternate between a cluster east and one west of home: cutting the order keeps
  // zig-zagging; moving stops between sorties gives one sortie per cluster.
  const std::size_t n = 8;
  std::vector<Vec3> p(n + 1, Vec3::Zero());
  for (std::size_t i = 0; i < n; ++i)
    p[i] = Vec3(i % 2 ? 50.0 : -50.0, static_cast<double>(i / 2), 0.0);
  const SortieCosts c = make_costs(
      n, 1.0, [&](std::size_t a, std::size_t b) { return (p[a] - p[b]).norm(); },
      [](std::size_t, std::size_t) { return 1u; });
  SortieLimits l;
  l.reserve = 0.0;
  l.max_flight_time_s = 100 + 3 + 4 + 1;  // one cluster: 50 out, 3 along it, 50 back, 4 holds
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  const SortieSplit first = optimal_split(c, l, order);
  const SortieSplit s = improve_sorties(c, l, first);
  check_split(c, l, s);
  CHECK(s.total_s < first.total_s);
  REQUIRE(s.sorties.size() == 2);
  for (const Sortie& r : s.sorties) {
    for (std::size_t x : r.stops) CHECK(x % 2 == r.stops.front() % 2);
  }
  CHECK(s.total_s == Approx(2 * (50 + 3 + std::hypot(50.0, 3.0) + 4)));
}

TEST_CASE("waypoint cap: no sortie has more waypoints than allowed", "[sorties]") {
  const std::size_t n = 20;
  const SortieCosts c = make_costs(
      n, 1.0, [](std::size_t a, std::size_t b) { return a == b ? 0.0 : 1.0; },
      [n](std::size_t a, std::size_t b) { return (a == n || b == n) ? 2u : 3u; });
  SortieLimits l;
  l.max_waypoints = 14;  // 2 out + 3 per further stop + 2 back: at most 4 stops (2+9+2 = 13)
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  const SortieSplit s = split_into_sorties(c, l, order);
  check_split(c, l, s);
  CHECK(s.sorties.size() == 5);
  for (const Sortie& r : s.sorties) CHECK(r.waypoints <= 14);
}

TEST_CASE("a stop that alone does not fit is reported with the time it needs", "[sorties]") {
  const SortieCosts c = circle(5, 20, 1, 2);
  SortieLimits l;
  l.reserve = 0.0;
  l.max_flight_time_s = 2 * 20 + 2 - 0.5;  // one stop needs 42 s
  const std::vector<std::size_t> order{0, 1, 2, 3, 4};
  const SortieSplit s = split_into_sorties(c, l, order);
  CHECK(s.status == SplitStatus::StopOutOfReach);
  CHECK(s.stop_time_s == Approx(42.0));
  CHECK(s.sorties.empty());
}
