// Roadmap, shortest paths, shortcutting and the inspection path, checked with plain ray and
// distance queries (independent of FreeSpace's bisection).
#include <catch2/catch.hpp>

#include <cmath>
#include <queue>

#include "core/error.hpp"
#include "core/free_space/free_space.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"
#include "core/route/inspection_path.hpp"
#include "core/route/path_shortcut.hpp"
#include "core/route/roadmap.hpp"
#include "core/route/shortest_paths.hpp"
#include "core/route/tour.hpp"
#include "tests/scenes.hpp"

using namespace sightline;

namespace {

// The segment crosses no triangle and keeps `clearance` at samples every clearance / 10.
bool segment_ok(const RayCaster& rc, const Vec3& a, const Vec3& b, double clearance) {
  if (rc.occluded(a, b)) return false;
  const double len = (b - a).norm();
  const double step = clearance / 10.0;
  const auto n = static_cast<std::size_t>(std::ceil(len / step)) + 1;
  for (std::size_t i = 0; i <= n; ++i) {
    const Vec3 p = a + (b - a) * (static_cast<double>(i) / static_cast<double>(n));
    if (rc.distance_to_surface(p) < clearance - 1e-6) return false;
  }
  return true;
}

std::size_t bad_edges(const RayCaster& rc, const Roadmap& map, double clearance) {
  std::vector<std::uint8_t> bad(map.edges.size(), 0);
  parallel_for(map.edges.size(), [&](std::size_t i) {
    const auto& e = map.edges[i];
    bad[i] = segment_ok(rc, map.nodes[e.a], map.nodes[e.b], clearance) ? 0 : 1;
  });
  std::size_t count = 0;
  for (auto f : bad) count += f;
  return count;
}

std::size_t bad_segments(const RayCaster& rc, const std::vector<Vec3>& pts, double clearance) {
  std::size_t count = 0;
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (!segment_ok(rc, pts[i - 1], pts[i], clearance)) ++count;
  return count;
}

// A wall x in [-0.05, 0.05] spanning the workspace's height and y up to 3: the only way from
// x < 0 to x > 0 is through the gap y in (3, 5].
RawMesh wall_scene() {
  return test::box_raw({-0.05, -6, -6}, {0.05, 3, 6});
}

// Shortest planar path from (-2, 0) to (2, 0) around the wall's end with clearance c: tangent
// to the circle of radius c at each end corner, an arc on each, and the 0.1 m along the top.
double wall_detour(double c) {
  const double dx = 1.95, dy = 3.0;
  const double d = std::hypot(dx, dy);
  const double tangent = std::sqrt(d * d - c * c);
  const double theta = std::atan2(dy, dx) + std::asin(c / d);
  return 2.0 * (tangent + c * theta) + 0.1;
}

// `count` random boxes in [-10, 10]^3 (sizes 0.5 .. 3 m).
RawMesh clutter_scene(std::size_t count, std::uint64_t seed) {
  RawMesh raw;
  for (std::size_t i = 0; i < count; ++i) {
    Rng rng = Rng::for_item(seed, 7, i);
    const Vec3 c(rng.uniform(-9, 9), rng.uniform(-9, 9), rng.uniform(-9, 9));
    const Vec3 h(rng.uniform(0.25, 1.5), rng.uniform(0.25, 1.5), rng.uniform(0.25, 1.5));
    test::append(raw, test::box_raw(c - h, c + h));
  }
  return raw;
}

std::vector<Vec3> free_points(const FreeSpace& space, std::size_t count, std::uint64_t seed) {
  std::vector<Vec3> out;
  const Aabb& w = space.workspace();
  for (std::uint64_t i = 0; out.size() < count; ++i) {
    Rng rng = Rng::for_item(seed, 11, i);
    const Vec3 p(rng.uniform(w.min.x(), w.max.x()), rng.uniform(w.min.y(), w.max.y()),
                 rng.uniform(w.min.z(), w.max.z()));
    if (space.is_free(p)) out.push_back(p);
  }
  return out;
}

Aabb cube_box(double h) {
  Aabb b;
  b.add(Vec3::Constant(-h));
  b.add(Vec3::Constant(h));
  return b;
}

}  // namespace

TEST_CASE("roadmap around a wall: valid edges, detour close to the analytic length",
          "[roadmap]") {
  const Mesh mesh = build_mesh(wall_scene());
  const RayCaster rc(mesh);
  const double c = 0.2;
  const FreeSpace space(rc, mesh, cube_box(5), c);
  const std::vector<Vec3> guards = {{-2, 0, 0}, {2, 0, 0}, {-3, 2, 2}, {3, -3, -2}};
  REQUIRE(rc.occluded(guards[0], guards[1]));

  RoadmapOptions options;
  options.seed = GENERATE(1, 2, 3, 4, 5);
  const Roadmap map = build_roadmap(space, guards, {-4, -4, 0}, options);
  CHECK(map.start_free);
  CHECK(map.unreachable_guards.empty());
  CHECK(map.stats.nodes == map.nodes.size());
  CHECK(map.stats.edges == map.edges.size());
  CHECK(map.offsets.back() == 2 * map.edges.size());
  CHECK(bad_edges(rc, map, c) == 0);

  const ShortestPaths sp = compute_shortest_paths(map);
  REQUIRE(sp.n == 5);
  CHECK(sp.terminal_guard[0] == -1);
  // Terminal 1 = guard 0 at (-2, 0, 0), terminal 2 = guard 1 at (2, 0, 0).
  const std::vector<Vec3> raw = sp.polyline(map, 1, 2);
  CHECK(polyline_length(raw) == Approx(sp.at(1, 2)).epsilon(1e-9));
  const std::size_t keep[] = {0, raw.size() - 1};
  const ShortcutResult cut = shortcut_path(space, raw, keep);
  const double length = polyline_length(cut.points);
  const double analytic = wall_detour(c);
  INFO("roadmap " << sp.at(1, 2) << " shortcut " << length << " analytic " << analytic);
  CHECK(cut.points.front() == guards[0]);
  CHECK(cut.points.back() == guards[1]);
  CHECK(length <= polyline_length(raw) + 1e-9);
  CHECK(length >= 4.0);
  CHECK(length >= analytic * (1.0 - 1e-4));
  // Random roadmap vertices + local smoothing: typically within ~2-8 % (seed 3: 1.8 %), but
  // not always (seed 2 stays ~26 % over). See the benchmark/report for the spread.
  CHECK(length <= analytic * 1.3);
  CHECK(bad_segments(rc, cut.points, c) == 0);
}

TEST_CASE("a guard sealed in a hollow box is unreachable, the others connect", "[roadmap]") {
  RawMesh raw = test::box_raw({1, 1, 1}, {3, 3, 3});
  RawMesh inner = test::box_raw({1.2, 1.2, 1.2}, {2.8, 2.8, 2.8});
  // Inner walls face into the cavity, so the cavity is free space and the shell is solid.
  for (auto& t : inner.triangles) std::swap(t[1], t[2]);
  test::append(raw, inner);
  const Mesh mesh = build_mesh(raw);
  const RayCaster rc(mesh);
  const double c = 0.15;
  const FreeSpace space(rc, mesh, cube_box(5), c);
  const std::vector<Vec3> guards = {{-3, -3, -3}, {2, 2, 2}, {3, -3, 0},
                                    {2.9, 2, 2} /* in the shell */, {-3, 3, 1}};
  REQUIRE(space.is_free(guards[1]));
  REQUIRE_FALSE(space.is_free(guards[3]));

  RoadmapOptions options;
  options.max_nodes = 1500;
  options.batch = 200;
  const Roadmap map = build_roadmap(space, guards, {0, -4, 0}, options);
  CHECK(map.unreachable_guards == std::vector<std::uint32_t>{1, 3});
  CHECK(map.guard_reachable == std::vector<std::uint8_t>{1, 0, 1, 0, 1});
  CHECK(map.nodes.size() <= options.max_nodes);
  CHECK(map.stats.rounds > 0);  // it kept trying until the budget ran out
  CHECK(bad_edges(rc, map, c) == 0);

  const ShortestPaths sp = compute_shortest_paths(map);
  CHECK(sp.n == 4);
  CHECK(sp.terminal_guard == std::vector<std::int64_t>{-1, 0, 2, 4});
  const std::size_t order[] = {0, 2, 1, 3};
  const InspectionPath path = build_inspection_path(space, map, sp, order, true);
  CHECK(path.closed);
  CHECK(path.points.front() == Vec3(0, -4, 0));
  CHECK(path.points.back() == Vec3(0, -4, 0));
  std::vector<std::int64_t> visits;
  for (auto g : path.guard)
    if (g >= 0) visits.push_back(g);
  CHECK(visits == std::vector<std::int64_t>{2, 0, 4});
  CHECK(bad_segments(rc, path.points, c) == 0);
}

TEST_CASE("a start that is not free reaches nothing", "[roadmap]") {
  const Mesh mesh = build_mesh(test::box_raw({-1, -1, -1}, {1, 1, 1}));
  const RayCaster rc(mesh);
  const FreeSpace space(rc, mesh, cube_box(5), 0.1);
  const std::vector<Vec3> guards = {{3, 3, 3}, {-3, 3, 3}};
  const Roadmap map = build_roadmap(space, guards, {0, 0, 0});
  CHECK_FALSE(map.start_free);
  CHECK(map.unreachable_guards == std::vector<std::uint32_t>{0, 1});
  const ShortestPaths sp = compute_shortest_paths(map);
  CHECK(sp.n == 1);
  CHECK(sp.distance == std::vector<double>{0.0});
  RoadmapOptions bad;
  bad.neighbours = 0;
  CHECK_THROWS_AS(build_roadmap(space, guards, {3, 0, 0}, bad), ParameterError);
}

TEST_CASE("cluttered scene: triangle inequality, path length, determinism over threads",
          "[roadmap]") {
  const Mesh mesh = build_mesh(clutter_scene(25, 5));
  const RayCaster rc(mesh);
  const double c = 0.25;
  const FreeSpace space(rc, mesh, cube_box(10), c);
  const std::vector<Vec3> guards = free_points(space, 40, 9);
  const Vec3 start = free_points(space, 1, 21).front();

  RoadmapOptions options;
  options.seed = 17;
  auto run = [&](std::size_t threads) {
    ThreadLimit limit(threads);
    Roadmap map = build_roadmap(space, guards, start, options);
    ShortestPaths sp = compute_shortest_paths(map);
    std::vector<std::size_t> order(sp.n);
    for (std::size_t i = 0; i < sp.n; ++i) order[i] = i;
    InspectionPath path = build_inspection_path(space, map, sp, order, true);
    return std::make_tuple(std::move(map), std::move(sp), std::move(path));
  };
  const auto [map1, sp1, path1] = run(1);
  const auto [map2, sp2, path2] = run(2);

  CHECK(map1.unreachable_guards.empty());
  CHECK(bad_edges(rc, map1, c) == 0);

  // Determinism: identical roadmap, matrix and path.
  CHECK(map1.nodes == map2.nodes);
  REQUIRE(map1.edges.size() == map2.edges.size());
  bool same_edges = true;
  for (std::size_t i = 0; i < map1.edges.size(); ++i) {
    same_edges = same_edges && map1.edges[i].a == map2.edges[i].a &&
                 map1.edges[i].b == map2.edges[i].b &&
                 map1.edges[i].length == map2.edges[i].length;
  }
  CHECK(same_edges);
  CHECK(sp1.distance == sp2.distance);
  CHECK(path1.points == path2.points);
  CHECK(path1.guard == path2.guard);

  // Matrix: symmetric, zero diagonal, triangle inequality, paths realise the entries.
  const std::size_t n = sp1.n;
  REQUIRE(n == guards.size() + 1);
  std::size_t violations = 0;
  for (std::size_t i = 0; i < n; ++i) {
    CHECK(sp1.at(i, i) == 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      if (sp1.at(i, j) != sp1.at(j, i)) ++violations;
      for (std::size_t k = 0; k < n; ++k)
        if (sp1.at(i, k) > sp1.at(i, j) + sp1.at(j, k) + 1e-9) ++violations;
    }
  }
  CHECK(violations == 0);
  for (std::size_t i = 0; i < n; i += 7)
    for (std::size_t j = 0; j < n; j += 5) {
      const auto line = sp1.polyline(map1, i, j);
      CHECK(polyline_length(line) == Approx(sp1.at(i, j)).epsilon(1e-9).margin(1e-12));
      CHECK(line.front() == map1.nodes[sp1.terminal_node[i]]);
      CHECK(line.back() == map1.nodes[sp1.terminal_node[j]]);
    }

  // Inspection path: exact guards in order, closed, length = sum of segments, valid segments,
  // never longer than the roadmap legs.
  double legs = 0.0;
  for (std::size_t i = 0; i < n; ++i) legs += sp1.at(i, (i + 1) % n);
  CHECK(path1.path_length <= legs + 1e-9);
  CHECK(path1.path_length == Approx(polyline_length(path1.points)).epsilon(1e-12));
  CHECK(path1.points.front() == start);
  CHECK(path1.points.back() == start);
  std::vector<std::int64_t> visits;
  for (std::size_t i = 0; i < path1.points.size(); ++i) {
    if (path1.guard[i] < 0) continue;
    visits.push_back(path1.guard[i]);
    CHECK(path1.points[i] == guards[static_cast<std::size_t>(path1.guard[i])]);
  }
  std::vector<std::int64_t> expected(guards.size());
  for (std::size_t g = 0; g < guards.size(); ++g) expected[g] = static_cast<std::int64_t>(g);
  CHECK(visits == expected);
  CHECK(bad_segments(rc, path1.points, c) == 0);

  const std::size_t wrong[] = {1, 0};
  CHECK_THROWS_AS(build_inspection_path(space, map1, sp1, wrong, false), ParameterError);
}

TEST_CASE("shortcutting keeps the chosen vertices and never lengthens", "[roadmap]") {
  const Mesh mesh = build_mesh(wall_scene());
  const RayCaster rc(mesh);
  const FreeSpace space(rc, mesh, cube_box(5), 0.2);
  // A zig-zag on one side of the wall; vertex 3 must stay.
  const std::vector<Vec3> pts = {{-3, -3, 0}, {-1, -2, 1}, {-3, -1, 0}, {-1, 0, -1},
                                 {-3, 1, 0},  {-1, 2, 0},  {-3, 3, 0}};
  const std::size_t keep[] = {3};
  const ShortcutResult cut = shortcut_path(space, pts, keep);
  REQUIRE(cut.points.size() == 3);
  CHECK(cut.points[0] == pts[0]);
  CHECK(cut.points[1] == pts[3]);
  CHECK(cut.points[2] == pts[6]);
  CHECK(cut.source == std::vector<std::size_t>{0, 3, 6});
  CHECK(polyline_length(cut.points) <= polyline_length(pts));
  const std::size_t unsorted[] = {4, 2};
  CHECK_THROWS_AS(shortcut_path(space, pts, unsorted), ParameterError);
}

namespace {

// Plain Dijkstra over the roadmap's CSR from one node: the reference for exact distances.
std::vector<double> reference_distances(const Roadmap& map, std::uint32_t source) {
  std::vector<double> dist(map.node_count(), kInf);
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  dist[source] = 0.0;
  open.emplace(0.0, source);
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    if (d > dist[v]) continue;
    for (std::uint32_t e = map.offsets[v]; e < map.offsets[v + 1]; ++e) {
      const std::uint32_t u = map.adjacency[e];
      if (d + map.weights[e] < dist[u]) open.emplace(dist[u] = d + map.weights[e], u);
    }
  }
  return dist;
}

// Consecutive path nodes are roadmap edges (so the path keeps the roadmap's clearance).
bool along_edges(const Roadmap& map, const std::vector<std::uint32_t>& path) {
  for (std::size_t k = 1; k < path.size(); ++k) {
    const std::uint32_t v = path[k - 1], u = path[k];
    const auto first = map.adjacency.begin() + map.offsets[v];
    const auto last = map.adjacency.begin() + map.offsets[v + 1];
    if (std::find(first, last, u) == last) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("nearest-terminal legs: exact where a leg exists, upper bounds elsewhere, valid paths",
          "[roadmap][shortest_paths]") {
  const Mesh mesh = build_mesh(clutter_scene(25, 5));
  const RayCaster rc(mesh);
  const double c = 0.25;
  const FreeSpace space(rc, mesh, cube_box(10), c);
  // Two clusters of guards far apart: with one nearest leg each, the nearest-terminal legs
  // alone leave groups unjoined, which the Voronoi legs must join.
  std::vector<Vec3> guards;
  for (const Vec3& p : free_points(space, 400, 9)) {
    if (guards.size() < 36 && (p.x() < -6 || p.x() > 6)) guards.push_back(p);
  }
  REQUIRE(guards.size() == 36);
  const Vec3 start = free_points(space, 1, 21).front();
  RoadmapOptions ro;
  ro.seed = 17;
  const Roadmap map = build_roadmap(space, guards, start, ro);
  REQUIRE(map.unreachable_guards.empty());

  // 37 terminals: every pair a leg by default.
  const ShortestPaths exact = compute_shortest_paths(map);
  const std::size_t n = exact.n;
  REQUIRE(n == guards.size() + 1);
  CHECK(exact.exact);
  CHECK(exact.voronoi_legs == 0);
  CHECK(exact.nearest_legs == n * (n - 1) / 2);
  CHECK(exact.lower == exact.distance);
  // Exact mode against a plain Dijkstra from each terminal.
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<double> ref = reference_distances(map, exact.terminal_node[i]);
    for (std::size_t j = 0; j < n; ++j)
      if (std::abs(exact.at(i, j) - ref[exact.terminal_node[j]]) > 1e-9) ++wrong;
  }
  CHECK(wrong == 0);

  const std::size_t nearest = GENERATE(1, 3, 8);
  ShortestPathOptions few;
  few.nearest = nearest;
  few.all_pairs_up_to = 0;
  auto run = [&](std::size_t threads) {
    ThreadLimit limit(threads);
    return compute_shortest_paths(map, few);
  };
  const ShortestPaths sp = run(1);
  INFO("nearest " << nearest << ": " << sp.nearest_legs << " nearest legs, " << sp.voronoi_legs
                  << " Voronoi legs");
  CHECK_FALSE(sp.exact);
  CHECK(sp.nearest_legs >= n * nearest / 2);
  CHECK(sp.nearest_legs <= n * nearest);
  if (nearest == 1) CHECK(sp.voronoi_legs > 0);

  // Every pair is joined; legs' pairs are exact, the rest no shorter than exact; the lower
  // matrix is below exact; symmetry and the triangle inequality hold.
  std::size_t infinite = 0, below_exact = 0, leg_inexact = 0, lower_above = 0, violations = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double d = sp.at(i, j), e = exact.at(i, j);
      if (!std::isfinite(d)) ++infinite;
      if (d < e - 1e-9) ++below_exact;
      if (sp.lower[i * n + j] > e + 1e-9) ++lower_above;
      if (d != sp.at(j, i)) ++violations;
      for (std::size_t k = 0; k < n; ++k)
        if (sp.at(i, k) > d + sp.at(j, k) + 1e-9) ++violations;
    }
  for (std::size_t k = 0; k < sp.nearest_legs; ++k)
    if (std::abs(sp.at(sp.leg_from[k], sp.leg_to[k]) - exact.at(sp.leg_from[k], sp.leg_to[k])) >
        1e-9)
      ++leg_inexact;
  CHECK(infinite == 0);
  CHECK(below_exact == 0);
  CHECK(leg_inexact == 0);
  CHECK(lower_above == 0);
  CHECK(violations == 0);
  // Each terminal's nearest other terminal is a leg: its entry is exact.
  for (std::size_t i = 0; i < n; ++i) {
    double e = kInf, d = kInf;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i && exact.at(i, j) < e) e = exact.at(i, j), d = sp.at(i, j);
    CHECK(d == Approx(e).epsilon(1e-12));
  }

  // Paths: along roadmap edges, between the right terminals, as long as their entries.
  std::size_t bad_paths = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const auto nodes = sp.node_path(i, j);
      const auto line = sp.polyline(map, i, j);
      if (nodes.empty() || nodes.front() != sp.terminal_node[i] ||
          nodes.back() != sp.terminal_node[j] || !along_edges(map, nodes) ||
          std::abs(polyline_length(line) - sp.at(i, j)) > 1e-9 * (1.0 + sp.at(i, j)))
        ++bad_paths;
    }
  CHECK(bad_paths == 0);

  // Same on two threads.
  const ShortestPaths sp2 = run(2);
  CHECK(sp2.distance == sp.distance);
  CHECK(sp2.lower == sp.lower);
  CHECK(sp2.leg_nodes == sp.leg_nodes);
  CHECK(sp2.via == sp.via);

  // The tour on the legs: a valid closed path through every guard; its bound (on the lower
  // matrix) is below the exact matrix's best tour found and below its own length.
  TourOptions to;
  to.closed = true;
  const DistanceMatrix d(n, sp.distance), lower(n, sp.lower), e(n, exact.distance);
  to.bound_distances = &lower;
  const TourResult tour = solve_tour(d, to);
  to.bound_distances = nullptr;
  const TourResult exact_tour = solve_tour(e, to);
  CHECK(tour.lower_bound <= tour.improved_length);
  CHECK(tour.lower_bound <= exact_tour.improved_length + 1e-9);
  CHECK(tour_length(e, tour.order, true) <= tour.improved_length + 1e-9);
  const InspectionPath path = build_inspection_path(space, map, sp, tour.order, true);
  CHECK(path.points.front() == start);
  CHECK(path.points.back() == start);
  std::size_t visits = 0;
  for (auto g : path.guard) visits += g >= 0 ? 1 : 0;
  CHECK(visits == guards.size());
  CHECK(bad_segments(rc, path.points, c) == 0);
  CHECK_THROWS_AS(compute_shortest_paths(map, ShortestPathOptions{0, 0}), ParameterError);
}
