// Floor-plan sectors (--fov H): the in-view test, the heading choice and plans with headings,
// against brute force.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/planar/guards.hpp"
#include "core/planar/heading_choice.hpp"
#include "core/random.hpp"
#include "io/planar_file.hpp"
#include "tests/file_text.hpp"
#include "tests/planar_brute_force.hpp"

using namespace sightline;
using sightline::test::brute_coverage;
using sightline::test::brute_sees;

namespace {

// The square room [-5, 5]^2; its walls, as edges, are the four sides.
PlanarScene square_room() {
  const PlanarPolygon p{{{-5, -5}, {5, -5}, {5, 5}, {-5, 5}}, {}};
  return PlanarScene(PlanarWorkspace::interior({&p, 1}));
}

SensorConstraints no_incidence_limit() {
  SensorConstraints sc;
  sc.max_incidence_deg = 90;
  return sc;
}

// Length of inspected wall seen from v with a sector, by brute force over points every `step`
// metres; on_wall, if given, is increased by the part on walls whose normal is wall_normal.
double brute_seen_length(const PlanarWorkspace& ws, const SensorConstraints& sc, const Vec2& v,
                         double fov, double heading, double step, double* on_wall = nullptr,
                         const Vec2& wall_normal = Vec2(0, 0)) {
  double seen = 0;
  for (std::uint32_t e = 0; e < ws.edges().size(); ++e) {
    const PlanarEdge& edge = ws.edges()[e];
    if (!edge.inspect) continue;
    const int n = static_cast<int>(std::ceil(edge.length / step));
    for (int k = 0; k < n; ++k) {
      const double t = (k + 0.5) / n;
      const Vec2 c = ws.vertices()[edge.a] + t * (ws.vertices()[edge.b] - ws.vertices()[edge.a]);
      if (!brute_sees(ws, sc, e, c, v, fov, heading)) continue;
      seen += edge.length / n;
      if (on_wall && edge.normal.isApprox(wall_normal)) *on_wall += edge.length / n;
    }
  }
  return seen;
}

double length_of(const PlanarPieceSet& pieces, const std::vector<std::uint32_t>& ids) {
  double len = 0;
  for (auto id : ids) len += pieces.pieces[id].length;
  return len;
}

}  // namespace

TEST_CASE("a 90 degree sector at the centre of a square room sees exactly the wall it faces",
          "[planar][sector]") {
  const PlanarScene s = square_room();
  const SensorConstraints sc = no_incidence_limit();
  const PlanarPieceSet pieces = make_pieces(s.workspace(), 0.25);
  const PlanarVisibility k(s, pieces, sc);
  const PlanarSector sector{90.0, std::nullopt};
  for (double heading : {0.0, 90.0, 180.0, -90.0}) {
    INFO("heading " << heading);
    const Vec2 facing(std::cos(deg_to_rad(heading)), std::sin(deg_to_rad(heading)));
    const SectorView view = SectorView::of(sector, heading);
    std::vector<std::uint32_t> seen;
    k.visible_from({0, 0}, seen, {}, nullptr, &view);
    // The kernel: every piece of the facing wall (normal -facing), and nothing else.
    for (auto id : seen) CHECK(pieces.pieces[id].normal.isApprox(-facing));
    CHECK(length_of(pieces, seen) == Approx(10.0));
    for (std::uint32_t id = 0; id < pieces.count(); ++id)
      CHECK(k.sees({0, 0}, id, &view) == std::binary_search(seen.begin(), seen.end(), id));
    // Brute force over points: 10 m seen, all of it on that wall.
    double on_wall = 0;
    const double brute = brute_seen_length(s.workspace(), sc, {0, 0}, 90.0, heading, 0.001,
                                           &on_wall, -facing);
    CHECK(brute == Approx(10.0).epsilon(0.01));
    CHECK(on_wall == Approx(brute));
  }
  // Omnidirectional, the same guard sees all 40 m; a 360 degree sector too.
  std::vector<std::uint32_t> all;
  k.visible_from({0, 0}, all);
  CHECK(length_of(pieces, all) == Approx(40.0));
  const SectorView full = SectorView::of({360.0, std::nullopt}, 17.0);
  std::vector<std::uint32_t> full_seen;
  k.visible_from({0, 0}, full_seen, {}, nullptr, &full);
  CHECK(full_seen == all);
}

TEST_CASE("a sector looking away from the only walls sees nothing", "[planar][sector]") {
  // Exterior mode around the unit square: only the square's four walls need inspection.
  const PlanarPolygon sq{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {}};
  const PlanarScene s(PlanarWorkspace::exterior({&sq, 1}, 5.0));
  const SensorConstraints sc = no_incidence_limit();
  const PlanarPieceSet pieces = make_pieces(s.workspace(), 0.05);
  const PlanarVisibility k(s, pieces, sc);
  const Vec2 v(3, 0.5);
  for (double fov : {60.0, 90.0, 179.0}) {
    const PlanarSector sector{fov, std::nullopt};
    std::vector<std::uint32_t> seen;
    const SectorView away = SectorView::of(sector, 0.0);
    std::size_t tests = 0;
    k.visible_from(v, seen, {}, &tests, &away);
    CHECK(seen.empty());
    CHECK(tests == 0);  // culled by the sector before any sight line
    CHECK(brute_seen_length(s.workspace(), sc, v, fov, 0.0, 0.001) == 0.0);
    // Turned round, it sees the wall x = 1 (1 m) and nothing else.
    const SectorView back = SectorView::of(sector, 180.0);
    k.visible_from(v, seen, {}, nullptr, &back);
    CHECK(length_of(pieces, seen) == Approx(1.0));
    CHECK(brute_seen_length(s.workspace(), sc, v, fov, 180.0, 0.001) == Approx(1.0).epsilon(0.01));
  }
}

TEST_CASE("the chosen heading keeps the target in view and sees the most weight",
          "[planar][sector]") {
  Rng rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = 1 + rng.below(30);
    std::vector<Vec2> dirs;
    std::vector<double> weights;
    for (std::size_t i = 0; i < n; ++i) {
      const double a = rng.uniform(-kPi, kPi);
      dirs.push_back(rng.uniform(0.5, 3.0) * Vec2(std::cos(a), std::sin(a)));
      weights.push_back(rng.uniform(0.1, 1.0));
    }
    const std::size_t target = rng.below(n);
    const double fov_deg = std::vector<double>{10, 45, 60, 90, 150, 200, 300, 360}[rng.below(8)];
    INFO("trial " << trial << " fov " << fov_deg);
    const double half = 0.5 * deg_to_rad(fov_deg);
    const double h = best_heading(dirs, weights, target, deg_to_rad(fov_deg));
    CHECK(h > -kPi - 1e-12);
    CHECK(h <= kPi + 1e-12);
    const SectorView view(h, half);
    REQUIRE(view.contains(dirs[target]));
    double got = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (view.contains(dirs[i])) got += weights[i];
    // Brute force: one best sector has an item on an edge, so try both edges at every item
    // (pulled in by a hair) and keep those holding the target.
    double best = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const double a = std::atan2(dirs[j].y(), dirs[j].x());
      for (double c : {a + half - 1e-7, a - half + 1e-7}) {
        const Vec2 f(std::cos(c), std::sin(c));
        auto in = [&](const Vec2& d) { return std::acos(std::clamp(f.dot(d) / d.norm(), -1.0, 1.0)) <= half; };
        if (!in(dirs[target])) continue;
        double w = 0;
        for (std::size_t i = 0; i < n; ++i)
          if (in(dirs[i])) w += weights[i];
        best = std::max(best, w);
      }
    }
    CHECK(got >= best - 1e-9);
    // Every item the choice sees lies strictly inside: round-off cannot drop it.
    for (std::size_t i = 0; i < n; ++i)
      if (view.contains(dirs[i])) CHECK(SectorView(h, half - 0.5 * kHeadingSlack).contains(dirs[i]));
  }
}

TEST_CASE("plans with a sector reach their target and match a brute-force count within 1%",
          "[planar][sector]") {
  const PlanarScene office =
      io::load_planar_scene(test::source_path("scenes/office.geojson"), io::PlanarMode::Interior);
  const PlanarScene h2 =
      io::load_planar_scene(test::source_path("scenes/hilbert2.geojson"), io::PlanarMode::Interior);
  SensorConstraints a;
  a.max_incidence_deg = 60;
  SensorConstraints b;
  b.max_incidence_deg = 70;
  b.max_range = 6.0;
  struct Case {
    const PlanarScene* scene;
    SensorConstraints sc;
    PlanarSector sector;
  };
  for (const Case& c : {Case{&h2, a, {60.0, std::nullopt}}, Case{&office, b, {90.0, std::nullopt}},
                        Case{&h2, a, {90.0, 45.0}}}) {
    INFO("fov " << c.sector.fov_deg);
    const PlanarPieceSet pieces =
        make_pieces(c.scene->workspace(), default_piece_length(c.scene->workspace(), c.sc.max_range));
    const PlanarVisibility k(*c.scene, pieces, c.sc);
    PlanarGuardOptions opt;
    opt.coverage_target = 0.95;
    opt.sector = c.sector;
    const PlanarGuardResult r = select_planar_guards(k, opt);
    // Complete, or partial only through unreachable wall (the office's range limit).
    CHECK((r.status == CoverageStatus::Complete || r.status == CoverageStatus::Partial));
    CHECK(r.fraction_of_reachable() >= 0.95 - 1e-12);
    const double brute = brute_coverage(c.scene->workspace(), c.sc, r.guards, 0.01, c.sector.fov_deg);
    CHECK(std::abs(brute - r.fraction()) <= 0.01);
    if (c.sector.fixed_heading_deg)
      for (const auto& g : r.guards) CHECK(g.heading_deg == *c.sector.fixed_heading_deg);
    // The sector costs guards: omnidirectional guards need fewer.
    PlanarGuardOptions omni = opt;
    omni.sector.reset();
    CHECK(select_planar_guards(k, omni).guards.size() < r.guards.size());
  }
}

TEST_CASE("sector plans are the same on 1 and 2 threads", "[planar][sector][determinism]") {
  const PlanarScene s =
      io::load_planar_scene(test::source_path("scenes/office.geojson"), io::PlanarMode::Interior);
  SensorConstraints sc;
  sc.max_incidence_deg = 60;
  const PlanarPieceSet pieces = make_pieces(s.workspace(), default_piece_length(s.workspace(), kInf));
  const PlanarVisibility k(s, pieces, sc);
  auto run = [&](std::size_t threads) {
    ThreadLimit limit(threads);
    PlanarGuardOptions opt;
    opt.seed = 3;
    opt.sector = PlanarSector{75.0, std::nullopt};
    return select_planar_guards(k, opt);
  };
  const PlanarGuardResult one = run(1), two = run(2);
  REQUIRE(one.guards.size() == two.guards.size());
  for (std::size_t g = 0; g < one.guards.size(); ++g) {
    CHECK(one.guards[g].position == two.guards[g].position);
    CHECK(one.guards[g].heading_deg == two.guards[g].heading_deg);
    CHECK(one.guards[g].seen == two.guards[g].seen);
  }
}

TEST_CASE("sector angles outside 0 < H <= 360 degrees name --fov", "[planar][sector]") {
  for (double bad : {0.0, -10.0, 360.5, std::nan("")}) {
    PlanarGuardOptions opt;
    opt.sector = PlanarSector{bad, std::nullopt};
    try {
      opt.validate();
      FAIL("accepted " << bad);
    } catch (const ParameterError& e) {
      CHECK(e.key() == "fov");
    }
  }
  PlanarGuardOptions opt;
  opt.sector = PlanarSector{360.0, std::nullopt};
  CHECK_NOTHROW(opt.validate());
  opt.sector = PlanarSector{90.0, kInf};
  CHECK_THROWS_AS(opt.validate(), ParameterError);
}
