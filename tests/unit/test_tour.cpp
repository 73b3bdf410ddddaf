#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <vector>

#include "core/route/distance_matrix.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"
#include "core/route/tour.hpp"
#include "core/route/tour_bound.hpp"
#include "core/route/tour_construction.hpp"
#include "core/route/tour_improvement.hpp"

using namespace sightline;

namespace {

DistanceMatrix euclidean(std::size_t n, int dims, Rng& rng) {
  std::vector<std::array<double, 3>> p(n);
  for (auto& q : p) {
    for (int k = 0; k < 3; ++k) q[static_cast<std::size_t>(k)] = k < dims ? rng.uniform() : 0.0;
  }
  DistanceMatrix d(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = p[i][0] - p[j][0], dy = p[i][1] - p[j][1], dz = p[i][2] - p[j][2];
      d.set(i, j, std::sqrt(dx * dx + dy * dy + dz * dz));
    }
  }
  return d;
}

// Shortest-path metric of a random connected graph (a random tree plus extra random edges).
DistanceMatrix graph_metric(std::size_t n, Rng& rng) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> g(n * n, inf);
  for (std::size_t i = 0; i < n; ++i) g[i * n + i] = 0.0;
  const auto add = [&](std::size_t a, std::size_t b) {
    const double w = rng.uniform(0.1, 1.0);
    g[a * n + b] = std::min(g[a * n + b], w);
    g[b * n + a] = g[a * n + b];
  };
  for (std::size_t v = 1; v < n; ++v) add(v, static_cast<std::size_t>(rng.below(v)));
  for (std::size_t e = 0; e < n; ++e) {
    const auto a = static_cast<std::size_t>(rng.below(n));
    const auto b = static_cast<std::size_t>(rng.below(n));
    if (a != b) add(a, b);
  }
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        g[i * n + j] = std::min(g[i * n + j], g[i * n + k] + g[k * n + j]);
      }
    }
  }
  return DistanceMatrix(n, g);
}

// Optimal length by enumerating every order with the first node fixed.
double brute_force(const DistanceMatrix& d, bool closed, std::size_t start) {
  const std::size_t n = d.size();
  std::vector<std::size_t> rest;
  for (std::size_t v = 0; v < n; ++v) {
    if (v != start) rest.push_back(v);
  }
  double best = std::numeric_limits<double>::infinity();
  std::vector<std::size_t> order(n);
  order[0] = start;
  do {
    std::copy(rest.begin(), rest.end(), order.begin() + 1);
    best = std::min(best, tour_length(d, order, closed));
  } while (std::next_permutation(rest.begin(), rest.end()));
  return best;
}

bool is_permutation_of_all(const std::vector<std::size_t>& order, std::size_t n) {
  std::vector<std::size_t> s = order;
  std::sort(s.begin(), s.end());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != i) return false;
  }
  return s.size() == n;
}

}  // namespace

TEST_CASE("distance matrix is symmetric and rejects bad entries", "[tour]") {
  DistanceMatrix d(3);
  d.set(0, 2, 1.5);
  CHECK(d.d(2, 0) == 1.5);
  CHECK(d.d(0, 0) == 0.0);
  CHECK_THROWS_AS(d.set(0, 1, std::nan("")), ParameterError);
  CHECK_THROWS_AS(d.set(0, 1, -1.0), ParameterError);
  CHECK_THROWS_AS(d.set(0, 1, std::numeric_limits<double>::infinity()), ParameterError);
  CHECK_THROWS_AS(d.set(1, 1, 2.0), ParameterError);
  CHECK_THROWS_AS(d.set(0, 3, 1.0), ParameterError);
  CHECK_THROWS_AS(DistanceMatrix(2, {0, 1, 2, 0}), ParameterError);
  CHECK_THROWS_AS(DistanceMatrix(2, {0, -1, -1, 0}), ParameterError);
  CHECK_THROWS_AS(DistanceMatrix(2, {0, std::nan(""), std::nan(""), 0}), ParameterError);
  CHECK_THROWS_AS(DistanceMatrix(2, {0, 1, 1}), ParameterError);
}

TEST_CASE("solve_tour rejects bad options", "[tour]") {
  DistanceMatrix d(4);
  TourOptions o;
  o.start = 4;
  CHECK_THROWS_AS(solve_tour(d, o), ParameterError);
}

TEST_CASE(
    "a stop that has already passed still gives a valid tour: the MST walk and the first "
    "descent complete, the bound stays a bound",
    "[tour]") {
  Rng rng(5);
  const DistanceMatrix d = euclidean(40, 2, rng);
  std::vector<std::size_t> every(40);
  std::iota(every.begin(), every.end(), std::size_t{0});
  for (const bool closed : {false, true}) {
    const TourResult r =
        solve_tour(d, TourOptions{.closed = closed, .start = 3, .stop = StopCondition::passed()});
    CHECK(std::is_permutation(r.order.begin(), r.order.end(), every.begin(), every.end()));
    CHECK(r.order.front() == 3);
    CHECK(r.improved_length <= r.mst_preorder_length + 1e-9);
    CHECK(r.lower_bound <= r.improved_length + 1e-9);
    CHECK(r.lower_bound > 0.0);
  }
}

TEST_CASE("tiny instances are handled exactly", "[tour]") {
  for (const bool closed : {false, true}) {
    TourOptions o;
    o.closed = closed;
    const TourResult r0 = solve_tour(DistanceMatrix(0), o);
    CHECK(r0.order.empty());
    CHECK(r0.improved_length == 0.0);

    const TourResult r1 = solve_tour(DistanceMatrix(1), o);
    CHECK(r1.order == std::vector<std::size_t>{0});
    CHECK(r1.improved_length == 0.0);
    CHECK(r1.lower_bound == 0.0);

    DistanceMatrix d2(2);
    d2.set(0, 1, 3.0);
    o.start = 1;
    const TourResult r2 = solve_tour(d2, o);
    CHECK(r2.order == std::vector<std::size_t>{1, 0});
    CHECK(r2.improved_length == (closed ? 6.0 : 3.0));
    CHECK(r2.lower_bound == r2.improved_length);

    DistanceMatrix d3(3);
    d3.set(0, 1, 1.0);
    d3.set(1, 2, 1.0);
    d3.set(0, 2, 1.5);
    o.start = 0;
    const TourResult r3 = solve_tour(d3, o);
    CHECK(r3.order[0] == 0);
    CHECK(r3.improved_length == Approx(closed ? 3.5 : 2.0));
    CHECK(r3.lower_bound == r3.improved_length);
    o.start = 2;
    const TourResult r3b = solve_tour(d3, o);
    CHECK(r3b.order[0] == 2);
    CHECK(r3b.improved_length == Approx(closed ? 3.5 : 2.0));
  }
}

TEST_CASE("improved tours match brute force on small random instances", "[tour]") {
  struct Kind {
    const char* name;
    int dims;  // 0 = graph metric
  };
  for (const Kind kind : {Kind{"square", 2}, Kind{"cube", 3}, Kind{"graph", 0}}) {
    for (std::size_t n = 4; n <= 10; ++n) {
      const std::size_t instances = n <= 8 ? 12 : 4;
      for (std::size_t inst = 0; inst < instances; ++inst) {
        Rng rng = Rng::for_item(1234, n, inst * 7 + static_cast<std::uint64_t>(kind.dims));
        const DistanceMatrix d =
            kind.dims > 0 ? euclidean(n, kind.dims, rng) : graph_metric(n, rng);
        for (const bool closed : {false, true}) {
          TourOptions o;
          o.closed = closed;
          o.start = static_cast<std::size_t>(rng.below(n));
          o.seed = inst;
          const TourResult r = solve_tour(d, o);
          const double opt = brute_force(d, closed, o.start);
          INFO(kind.name << " n=" << n << " instance=" << inst << " closed=" << closed);
          REQUIRE(is_permutation_of_all(r.order, n));
          CHECK(r.order[0] == o.start);
          CHECK(r.improved_length == Approx(tour_length(d, r.order, closed)).margin(1e-12));
          CHECK(std::abs(r.improved_length - opt) <= 1e-9);
          CHECK(r.improved_length <= r.mst_preorder_length);
          CHECK(r.lower_bound <= opt + 1e-9);
          CHECK(r.lower_bound > 0.0);
          CHECK(r.mst_preorder_length <= 2.0 * opt + 1e-9);
        }
      }
    }
  }
}

TEST_CASE("the Held-Karp bound never exceeds brute force, whatever the upper bound", "[tour]") {
  for (std::size_t inst = 0; inst < 30; ++inst) {
    Rng rng = Rng::for_item(99, 0, inst);
    const std::size_t n = 4 + inst % 6;
    const DistanceMatrix d = inst % 2 ? graph_metric(n, rng) : euclidean(n, 2, rng);
    for (const bool closed : {false, true}) {
      BoundOptions b;
      b.closed = closed;
      b.start = static_cast<std::size_t>(rng.below(n));
      const double opt = brute_force(d, closed, b.start);
      // Exact, loose and missing upper bounds only change the step sizes.
      for (const double ub : {opt, 3.0 * opt, std::numeric_limits<double>::infinity()}) {
        b.upper_bound = ub;
        const double lb = held_karp_bound(d, b);
        INFO("n=" << n << " instance=" << inst << " closed=" << closed << " ub=" << ub);
        CHECK(lb <= opt + 1e-9);
        CHECK(lb >= 0.5 * opt);  // sanity: at least half the optimum (MST-like)
      }
    }
  }
}

TEST_CASE("points on a circle give the circle polygon", "[tour]") {
  const std::size_t n = 60;
  // Shuffle the node numbering so the identity order is not the answer by accident.
  std::vector<std::size_t> label(n);
  std::iota(label.begin(), label.end(), 0);
  Rng rng(7);
  for (std::size_t i = n - 1; i > 0; --i) {
    std::swap(label[i], label[static_cast<std::size_t>(rng.below(i + 1))]);
  }
  std::vector<double> angle(n);
  for (std::size_t k = 0; k < n; ++k)
    angle[label[k]] = 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
  DistanceMatrix d(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      d.set(i, j,
            std::hypot(std::cos(angle[i]) - std::cos(angle[j]),
                       std::sin(angle[i]) - std::sin(angle[j])));
    }
  }
  const double side = 2.0 * std::sin(std::numbers::pi / static_cast<double>(n));
  for (const bool closed : {true, false}) {
    TourOptions o;
    o.closed = closed;
    o.start = label[17];
    const TourResult r = solve_tour(d, o);
    INFO("closed=" << closed);
    CHECK(r.improved_length == Approx(side * static_cast<double>(closed ? n : n - 1)));
    // Consecutive nodes are neighbours on the circle.
    std::vector<std::size_t> rank(n);
    for (std::size_t k = 0; k < n; ++k) rank[label[k]] = k;
    for (std::size_t k = 1; k < n; ++k) {
      const std::size_t step = (rank[r.order[k]] + n - rank[r.order[k - 1]]) % n;
      CHECK((step == 1 || step == n - 1));
    }
    CHECK(r.lower_bound <= r.improved_length);
    CHECK(r.lower_bound >= 0.99 * r.improved_length);
  }
}

TEST_CASE("tours are deterministic for a seed and any thread count", "[tour]") {
  Rng rng(42);
  const DistanceMatrix d = euclidean(300, 3, rng);
  for (const bool closed : {false, true}) {
    TourOptions o;
    o.closed = closed;
    o.start = 5;
    o.seed = 11;
    const TourResult a = solve_tour(d, o);
    TourResult b;
    {
      ThreadLimit one(1);
      b = solve_tour(d, o);
    }
    CHECK(a.order == b.order);
    CHECK(a.improved_length == b.improved_length);
    CHECK(a.lower_bound == b.lower_bound);
    CHECK(a.improved_length <= a.mst_preorder_length);
    CHECK(a.lower_bound <= a.improved_length);
    CHECK(a.improved_length <= 1.06 * a.lower_bound);
  }
}

TEST_CASE("improve_tour keeps the start of an open path and validates its input", "[tour]") {
  Rng rng(3);
  const DistanceMatrix d = euclidean(50, 2, rng);
  std::vector<std::size_t> order(50);
  std::iota(order.begin(), order.end(), 0);
  std::reverse(order.begin(), order.end());
  const double before = tour_length(d, order, false);
  const std::vector<std::size_t> out = improve_tour(d, order, false);
  CHECK(out[0] == 49);
  CHECK(is_permutation_of_all(out, 50));
  CHECK(tour_length(d, out, false) < before);
  std::vector<std::size_t> bad = order;
  bad[3] = bad[4];
  CHECK_THROWS_AS(improve_tour(d, bad, true), ParameterError);
  CHECK_THROWS_AS(improve_tour(d, {0, 1}, true), ParameterError);
}

TEST_CASE("the MST pre-order walk is rooted at the start", "[tour]") {
  Rng rng(5);
  const DistanceMatrix d = euclidean(40, 2, rng);
  const auto parent = minimum_spanning_tree(d, 7);
  CHECK(parent[7] == 7);
  const auto order = mst_preorder(d, 7);
  CHECK(order[0] == 7);
  CHECK(is_permutation_of_all(order, 40));
  CHECK_THROWS_AS(mst_preorder(d, 40), ParameterError);
}
