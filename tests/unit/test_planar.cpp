// Known answers for the planar workspace, visibility, guard selection and roadmap.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/planar/guards.hpp"
#include "core/planar/hilbert.hpp"
#include "core/planar/roadmap.hpp"
#include "io/planar_file.hpp"
#include "io/planar_geojson.hpp"
#include "io/planar_wkt.hpp"
#include "tests/file_text.hpp"
#include "tests/planar_brute_force.hpp"

using namespace sightline;
using sightline::test::brute_coverage;

namespace {

std::vector<Vec2> rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

PlanarScene interior(const PlanarPolygon& p) { return PlanarScene(PlanarWorkspace::interior({&p, 1})); }

// The L-shaped corridor: a 2 m horizontal leg y in [0, 2] and a 2 m vertical leg x in [8, 10];
// its one reflex vertex is (8, 2).
PlanarPolygon l_corridor() { return {{{0, 0}, {10, 0}, {10, 10}, {8, 10}, {8, 2}, {0, 2}}, {}}; }

// A comb: base strip [0, L] x [-H, 0] with N rectangular teeth W wide, D deep, G apart.
constexpr double kW = 2, kD = 2, kH = 1, kG = 3;
PlanarPolygon comb(int teeth) {
  PlanarPolygon p;
  const double len = teeth * kW + (teeth + 1) * kG;
  p.outer.push_back({0, -kH});
  p.outer.push_back({len, -kH});
  p.outer.push_back({len, 0});
  for (int i = teeth - 1; i >= 0; --i) {
    const double x0 = kG + i * (kW + kG);
    p.outer.push_back({x0 + kW, 0});
    p.outer.push_back({x0 + kW, kD});
    p.outer.push_back({x0, kD});
    p.outer.push_back({x0, 0});
  }
  p.outer.push_back({0, 0});
  return p;
}

PlanarGuardResult plan(const PlanarScene& scene, const SensorConstraints& sc, PlanarGuardOptions opt,
                       const PlanarPieceSet& pieces) {
  const PlanarVisibility kernel(scene, pieces, sc);
  return select_planar_guards(kernel, opt);
}

}  // namespace

TEST_CASE("planar polygons normalise orientation, normals point into the free region", "[planar]") {
  PlanarPolygon p{rect(0, 0, 10, 10), {rect(4, 4, 6, 6)}};
  std::reverse(p.outer.begin(), p.outer.end());  // clockwise input
  const PlanarWorkspace ws = PlanarWorkspace::interior({&p, 1});
  REQUIRE(ws.edges().size() == 8);
  CHECK(ws.inspect_length() == Approx(48.0));
  for (const auto& e : ws.edges()) {
    const Vec2 mid = 0.5 * (ws.vertices()[e.a] + ws.vertices()[e.b]);
    CHECK(ws.contains(mid + 0.01 * e.normal));
    CHECK_FALSE(ws.contains(mid - 0.01 * e.normal));
  }
  CHECK(ws.contains({1, 1}));
  CHECK_FALSE(ws.contains({5, 5}));
  CHECK_FALSE(ws.contains({11, 5}));
  CHECK(ws.reflex_vertices().size() == 4);  // the hole's corners

  // Invalid rings are typed errors.
  const PlanarPolygon bowtie{{{0, 0}, {2, 2}, {2, 0}, {0, 2}}, {}};
  CHECK_THROWS_AS(PlanarWorkspace::interior({&bowtie, 1}), GeometryError);
  const PlanarPolygon two{{{0, 0}, {1, 0}, {0, 0}}, {}};
  CHECK_THROWS_AS(PlanarWorkspace::interior({&two, 1}), GeometryError);
  const PlanarPolygon nan{{{0, 0}, {1, 0}, {0, std::nan("")}}, {}};
  CHECK_THROWS_AS(PlanarWorkspace::interior({&nan, 1}), GeometryError);
  const PlanarPolygon touching{rect(0, 0, 10, 10), {rect(0, 4, 2, 6)}};
  CHECK_THROWS_AS(PlanarWorkspace::interior({&touching, 1}), GeometryError);
  CHECK_THROWS_AS(PlanarWorkspace::exterior({&p, 1}, 0.0), ParameterError);
}

TEST_CASE("the Hilbert polygon has 4^(n+1) + 2 unit edges", "[planar]") {
  CHECK(PlanarWorkspace::interior(std::vector{hilbert_polygon(2)}).edges().size() == 66);
  CHECK(PlanarWorkspace::interior(std::vector{hilbert_polygon(3)}).edges().size() == 258);
  const PlanarScene h4 =
      io::load_planar_scene(test::source_path("scenes/hilbert4.geojson"), io::PlanarMode::Interior);
  CHECK(h4.workspace().edges().size() == 1026);
  for (const auto& e : h4.workspace().edges()) CHECK(e.length == 1.0);
}

TEST_CASE("exact segment tests: grazing a reflex vertex passes, entering the obstacle does not",
          "[planar]") {
  const PlanarScene s = interior(l_corridor());
  CHECK(s.segment_free({6, 1}, {9.5, 2.75}));   // grazes the reflex vertex (8, 2)
  CHECK_FALSE(s.segment_free({1, 1}, {1, 3}));  // crosses the wall y = 2
  CHECK(s.segment_free({1, 1}, {8, 2}));        // ends at the reflex vertex
  CHECK(s.segment_free({8, 2}, {8, 5}));        // along the wall x = 8
  CHECK_FALSE(s.segment_free({8, 2}, {7, 3}));  // leaves the corner into the obstacle
  CHECK_FALSE(s.segment_free({1, 1}, {9, 9}));  // cuts the corner
  CHECK(s.segment_free({0, 0}, {10, 0}));       // the whole bottom wall, through no obstacle
  CHECK_FALSE(s.segment_free({4, 2}, {9, 9}));  // from the wall y = 2 into its back side
}

TEST_CASE("a convex room with no constraints needs exactly one guard", "[planar]") {
  const PlanarPolygon room{{{0, 0}, {12, 0}, {14, 5}, {9, 11}, {1, 8}}, {}};
  const PlanarScene s = interior(room);
  SensorConstraints sc;
  sc.max_incidence_deg = 90;
  const PlanarPieceSet pieces = make_pieces(s.workspace(), default_piece_length(s.workspace(), kInf));
  for (std::uint64_t seed : {1, 2, 3}) {
    PlanarGuardOptions opt;
    opt.seed = seed;
    opt.coverage_target = 1.0;
    const PlanarGuardResult r = plan(s, sc, opt, pieces);
    CHECK(r.guards.size() == 1);
    CHECK(r.fraction() == Approx(1.0));
    CHECK(r.status == CoverageStatus::Complete);
  }
}

TEST_CASE("a comb needs one guard per tooth", "[planar]") {
  // No constraints, full coverage. Lower bound: the midpoint of tooth i's far wall is seen only
  // through its W-wide opening, from the cone |x - centre_i| <= (W/2)(1 + depth below / D);
  // at the base's bottom (H below) that half-width is W/2 (1 + H/D) = 2, and tooth centres are
  // W + G = 5 apart, so the cones are disjoint: N guards are necessary. Upper bound: a point at
  // the bottom of the base, below a tooth's centre, sees the whole (convex) base and the whole
  // tooth, so N suffice. No point sees two whole teeth (2 W H / D = 2 < G = 3), so a greedy
  // guard never does better than its own tooth, and pruning removes any base-only guard.
  for (int teeth : {3, 5}) {
    const PlanarScene s = interior(comb(teeth));
    SensorConstraints sc;
    sc.max_incidence_deg = 90;
    const PlanarPieceSet pieces = make_pieces(s.workspace(), 0.05);
    for (std::uint64_t seed : {1, 2, 3, 4}) {
      PlanarGuardOptions opt;
      opt.seed = seed;
      opt.coverage_target = 1.0;
      const PlanarGuardResult r = plan(s, sc, opt, pieces);
      CHECK(r.fraction() == Approx(1.0));
      CHECK(r.guards.size() == static_cast<std::size_t>(teeth));
    }
  }
}

TEST_CASE("a wall beyond range is not covered", "[planar]") {
  const PlanarScene s = interior({rect(0, 0, 10, 10), {}});
  SensorConstraints sc;
  sc.max_range = 3.0;
  sc.max_incidence_deg = 90;
  const PlanarPieceSet pieces = make_pieces(s.workspace(), 0.1);
  const PlanarVisibility k(s, pieces, sc);
  std::vector<std::uint32_t> seen;
  k.visible_from({1, 5}, seen);
  REQUIRE_FALSE(seen.empty());
  for (auto id : seen) CHECK((pieces.pieces[id].centre - Vec2(1, 5)).norm() <= 3.0);
  double left = 0;
  for (auto id : seen) {
    CHECK(pieces.pieces[id].centre.x() < 4.0);  // the far wall x = 10 is out of range
    if (pieces.pieces[id].centre.x() == 0.0) left += pieces.pieces[id].length;
  }
  CHECK(left == Approx(2 * std::sqrt(8.0)).margin(0.2));  // |y - 5| <= sqrt(3^2 - 1^2)
}

TEST_CASE("the shortest path through an L-shaped corridor bends at the reflex corner", "[planar]") {
  const PlanarScene s = interior(l_corridor());
  const std::vector<Vec2> t{{1, 1}, {9, 9}};
  const PlanarRoadmap rm = build_planar_roadmap(s, t);
  const PlanarDistances d = planar_shortest_paths(rm);
  CHECK(d.at(0, 1) == Approx(2 * std::sqrt(50.0)).epsilon(1e-12));
  CHECK(d.at(1, 0) == Approx(d.at(0, 1)).epsilon(1e-12));
  CHECK(d.at(0, 0) == 0.0);
  const auto path = d.path(rm, 0, 1);
  REQUIRE(path.size() == 3);
  CHECK(path[1] == Vec2(8, 2));

  // Clearance 0.5: the corner node moves along the bisector by 0.5 / sin(45 deg) to (8.5, 1.5).
  PlanarRoadmapOptions o;
  o.clearance = 0.5;
  const PlanarRoadmap rc = build_planar_roadmap(s, t, o);
  const PlanarDistances dc = planar_shortest_paths(rc);
  CHECK(dc.at(0, 1) == Approx(2 * std::sqrt(56.5)).epsilon(1e-6));
  CHECK_THROWS_AS(build_planar_roadmap(s, std::vector<Vec2>{{1, 1}, {5, 5}}), ParameterError);
}

TEST_CASE("exterior mode inspects the outside and never puts a guard inside a hole", "[planar]") {
  std::vector<PlanarPolygon> buildings{{rect(0, 0, 6, 4), {}}, {{{10, 0}, {14, 0}, {12, 5}}, {}}};
  const PlanarScene s(PlanarWorkspace::exterior(buildings, 3.0));
  SensorConstraints sc;
  sc.max_incidence_deg = 60;
  const PlanarPieceSet pieces = make_pieces(s.workspace(), 0.05);
  // The rectangle's walls get no pieces: only the buildings' perimeters need covering.
  CHECK(pieces.total_length == Approx(20.0 + 4.0 + 2 * std::sqrt(29.0)));
  PlanarGuardOptions opt;
  const PlanarGuardResult r = plan(s, sc, opt, pieces);
  CHECK(r.fraction() >= 0.99);
  for (const auto& g : r.guards) {
    CHECK(s.is_free(g.position));
    const Vec2 p = g.position;
    CHECK_FALSE((p.x() > 0 && p.x() < 6 && p.y() > 0 && p.y() < 4));
    const bool in_triangle = orient({10, 0}, {14, 0}, p) > 0 && orient({14, 0}, {12, 5}, p) > 0 &&
                             orient({12, 5}, {10, 0}, p) > 0;
    CHECK_FALSE(in_triangle);
  }
}

TEST_CASE("planar guards and distances are deterministic on 1 and 2 threads", "[planar]") {
  const PlanarScene s = interior(hilbert_polygon(3));
  SensorConstraints sc;
  sc.max_incidence_deg = 60;
  const PlanarPieceSet pieces = make_pieces(s.workspace(), default_piece_length(s.workspace(), kInf));
  auto run = [&](std::size_t threads) {
    ThreadLimit limit(threads);
    PlanarGuardOptions opt;
    opt.seed = 7;
    const PlanarGuardResult r = plan(s, sc, opt, pieces);
    std::vector<Vec2> pts;
    for (const auto& g : r.guards) pts.push_back(g.position);
    const PlanarRoadmap rm = build_planar_roadmap(s, pts);
    return std::make_pair(r, planar_shortest_paths(rm));
  };
  const auto [r1, d1] = run(1);
  const auto [r2, d2] = run(2);
  REQUIRE(r1.guards.size() == r2.guards.size());
  for (std::size_t i = 0; i < r1.guards.size(); ++i) CHECK(r1.guards[i].position == r2.guards[i].position);
  CHECK(r1.covered == r2.covered);
  CHECK(d1.matrix == d2.matrix);
  CHECK(d1.connected());
}

TEST_CASE("claimed planar coverage matches a brute-force boundary check within 1%", "[planar]") {
  const PlanarScene office =
      io::load_planar_scene(test::source_path("scenes/office.geojson"), io::PlanarMode::Interior);
  std::vector<std::pair<const PlanarScene*, SensorConstraints>> cases;
  const PlanarScene h2 = interior(hilbert_polygon(2));
  SensorConstraints a;
  a.max_incidence_deg = 60;
  SensorConstraints b;
  b.max_incidence_deg = 50;
  b.max_range = 6.0;
  cases.push_back({&h2, a});
  cases.push_back({&office, b});
  for (const auto& [scene, sc] : cases) {
    const PlanarPieceSet pieces = make_pieces(scene->workspace(), default_piece_length(scene->workspace(), sc.max_range));
    PlanarGuardOptions opt;
    opt.coverage_target = 0.95;
    const PlanarGuardResult r = plan(*scene, sc, opt, pieces);
    const double brute = brute_coverage(scene->workspace(), sc, r.guards, 0.01);
    CHECK(std::abs(brute - r.fraction()) <= 0.01);
  }
}

TEST_CASE("planar files: GeoJSON and WKT load, errors name the file", "[planar][io]") {
  const auto polys = io::parse_planar_wkt(
      "POLYGON ((0 0, 4 0, 4 4, 0 4, 0 0), (1 1, 2 1, 2 2, 1 2, 1 1))\n"
      "multipolygon (((10 0, 12 0, 12 2, 10 0)), ((20 0, 22 0, 22 2, 20 2, 20 0)))",
      "x.wkt");
  REQUIRE(polys.size() == 3);
  CHECK(polys[0].holes.size() == 1);
  CHECK(polys[0].outer.size() == 5);
  CHECK_THROWS_AS(io::parse_planar_wkt("LINESTRING (0 0, 1 1)", "x.wkt"), InputError);
  CHECK_THROWS_AS(io::parse_planar_wkt("POLYGON ((0 0, 1 0", "x.wkt"), InputError);

  const std::string gj = io::planar_geojson(polys);
  const auto back = io::parse_planar_geojson(gj, "x.geojson");
  REQUIRE(back.size() == 3);
  CHECK(back[0].holes.size() == 1);
  CHECK_THROWS_AS(io::parse_planar_geojson("{\"type\":\"Point\",\"coordinates\":[0,0]}", "x.geojson"),
                  InputError);
  CHECK_THROWS_AS(io::parse_planar_geojson("{nope", "x.geojson"), InputError);
  CHECK_NOTHROW(io::parse_planar_geojson(
      R"({"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[[[0,0],[1,0],[0,1],[0,0]]]}})",
      "f.geojson"));

  const auto dir = std::filesystem::temp_directory_path() / "sightline_test_planar";
  std::filesystem::create_directories(dir);
  const auto json_file = dir / "plan.json";
  std::ofstream(json_file) << gj;
  const auto wkt_file = dir / "plan.txt";
  std::ofstream(wkt_file) << "  POLYGON ((0 0, 4 0, 4 4, 0 4, 0 0))";
  const auto other = dir / "other.json";
  std::ofstream(other) << "{\"type\":\"Other\"}";
  const auto bad = dir / "bad.geojson";
  std::ofstream(bad) << io::planar_geojson(std::vector<PlanarPolygon>{{{{0, 0}, {2, 2}, {2, 0}, {0, 2}}, {}}});
  CHECK(io::is_planar_file(json_file));
  CHECK(io::is_planar_file(wkt_file));
  CHECK_FALSE(io::is_planar_file(other));
  CHECK(io::is_planar_file(test::source_path("scenes/corridors.geojson")));
  CHECK(io::load_planar_polygons(wkt_file).size() == 1);
  try {
    io::load_planar_scene(bad, io::PlanarMode::Interior);
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    CHECK(e.file() == bad.string());
  }
  CHECK_THROWS_AS(io::load_planar_polygons(dir / "missing.geojson"), InputError);
  std::filesystem::remove_all(dir);
}
