// Photogrammetry coverage (issue 26): K views per point and a pair within the triangulation
// angles. Known answers: the pair rule on a plane seen from guards on a circle; brute force on
// small scenes (per sample point, the guards that see it and their pair angles, against the
// planner's claim); K = 1 is the single-view loop; determinism.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "core/audit/coverage_audit.hpp"
#include "core/camera/frame.hpp"
#include "core/error.hpp"
#include "core/guards/guard_selection.hpp"
#include "core/guards/multiview_demand.hpp"
#include "core/guards/surface_workspace.hpp"
#include "core/guards/view_demand.hpp"
#include "core/guards/view_prune.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"
#include "tests/scenes.hpp"
#include "tests/setup.hpp"

using namespace sightline;

namespace {

using test::Setup;

// A view from angle `deg` off the +z normal, in the xz-plane, `r` metres from the origin.
Vec3 on_circle(double deg, double r) {
  return {r * std::sin(deg_to_rad(deg)), 0.0, r * std::cos(deg_to_rad(deg))};
}

// Independent of the planner: which guards see point p (normal n) under range, incidence,
// frustum (the frame's formula) and one occlusion ray each; their unit directions.
std::vector<Vec3> brute_views(const RayCaster& rc, const SensorConstraints& s, const Vec3& p,
                              const Vec3& n, const std::vector<Guard>& guards,
                              const CameraModel* camera, double eps) {
  std::vector<Vec3> dirs;
  const double cos_lim = std::cos(deg_to_rad(s.max_incidence_deg));
  for (const Guard& g : guards) {
    const Vec3 d = g.position - p;
    const double dist = d.norm();
    if (dist > s.max_range || dist < s.min_range) continue;
    if (!(n.dot(d) / dist >= cos_lim - 1e-12) || !(n.dot(d) > 0)) continue;
    if (camera) {
      const CameraFrame f = camera_frame(g.view);
      const Vec3 q = -d;
      const double depth = q.dot(f.forward);
      if (!(depth > 0) ||
          std::abs(q.dot(f.right)) > std::tan(deg_to_rad(camera->fov_h_deg) / 2) * depth ||
          std::abs(q.dot(f.up)) > std::tan(deg_to_rad(camera->fov_v_deg) / 2) * depth)
        continue;
    }
    if (rc.occluded(p + eps * n, g.position)) continue;
    dirs.push_back(d / dist);
  }
  return dirs;
}

// The pair rule by hand: some two directions at an angle in [lo, hi] degrees.
bool brute_rule(const std::vector<Vec3>& dirs, std::size_t k, double lo, double hi) {
  if (dirs.size() < k) return false;
  if (k < 2) return true;
  for (std::size_t a = 0; a < dirs.size(); ++a)
    for (std::size_t b = a + 1; b < dirs.size(); ++b) {
      const double ang = rad_to_deg(std::acos(std::clamp(dirs[a].dot(dirs[b]), -1.0, 1.0)));
      if (ang >= lo && ang <= hi) return true;
    }
  return false;
}

RawMesh small_scene() {
  RawMesh raw = test::box_raw({0, 0, 0}, {1, 1, 1});
  test::append(raw, test::box_raw({2, 0.5, 0}, {3, 1.5, 1}));
  test::append(raw, test::box_raw({0.5, 2.5, 0}, {1.5, 3.5, 2}));
  return raw;
}

// Area-uniform samples on the mesh: (point, normal).
std::vector<std::pair<Vec3, Vec3>> surface_points(const Mesh& mesh, int n, std::uint64_t seed) {
  std::vector<double> cdf(mesh.triangle_count());
  double acc = 0.0;
  for (std::size_t t = 0; t < cdf.size(); ++t) cdf[t] = (acc += mesh.areas[t]);
  Rng rng(seed);
  std::vector<std::pair<Vec3, Vec3>> out;
  for (int i = 0; i < n; ++i) {
    const std::size_t t =
        std::lower_bound(cdf.begin(), cdf.end(), rng.uniform() * acc) - cdf.begin();
    double a = rng.uniform(), b = rng.uniform();
    if (a + b > 1) a = 1 - a, b = 1 - b;
    out.emplace_back(mesh.corner(t, 0) + a * (mesh.corner(t, 1) - mesh.corner(t, 0)) +
                         b * (mesh.corner(t, 2) - mesh.corner(t, 0)),
                     mesh.normals[t]);
  }
  return out;
}

}  // namespace

TEST_CASE("the pair rule accepts and rejects at the stated angles", "[multiview]") {
  MultiViewRule rule;
  rule.views = 2;
  rule.prepare();
  const Vec3 a = on_circle(0, 1).normalized();
  for (double deg : {0.0, 5.0, 9.9, 10.1, 20.0, 44.9, 45.1, 60.0, 120.0}) {
    const Vec3 b = on_circle(deg, 1).normalized();
    CAPTURE(deg);
    CHECK(rule.pair_ok(a, b) == (deg >= 10.0 && deg <= 45.0));
  }
  rule.angle_lo_deg = 20, rule.angle_hi_deg = 30;
  rule.prepare();
  CHECK_FALSE(rule.pair_ok(a, on_circle(19.5, 1).normalized()));
  CHECK(rule.pair_ok(a, on_circle(25, 1).normalized()));
  CHECK_FALSE(rule.pair_ok(a, on_circle(30.5, 1).normalized()));
  // K views needed whatever the angles; a pair needed for K >= 2 only.
  const std::vector<Vec3> same{a, a, a};
  rule.views = 3;
  CHECK_FALSE(meets_rule(rule, same));
  rule.views = 1;
  CHECK(meets_rule(rule, same));
}

TEST_CASE("a plane seen by guards on a circle: the tally accepts a pair between lo and hi only",
          "[multiview]") {
  SensorConstraints s;
  s.max_incidence_deg = 80;
  Setup st(test::plane_raw(1.0, 0.0, 4), s, 0.05, 12.0);
  // The patch nearest the origin: guards on a 10 m circle around it in the xz-plane subtend
  // their angular separation there (the centre is within a patch size of the origin, which
  // moves the angles by less than 0.3 degrees at 10 m).
  std::uint32_t centre = 0;
  for (std::uint32_t i = 0; i < st.patches.count(); ++i)
    if (st.patches.patches[i].centre.norm() < st.patches.patches[centre].centre.norm()) centre = i;
  for (double sep : {5.0, 9.0, 11.0, 30.0, 44.0, 46.0, 60.0}) {
    CAPTURE(sep);
    GuardResult r;
    for (double deg : {-sep / 2, sep / 2}) {
      Guard g;
      g.position = st.patches.patches[centre].centre + on_circle(deg, 10.0);
      r.guards.push_back(g);
    }
    finish_guards(st.kernel, false, r);
    MultiViewRule rule;
    rule.views = 2;
    tally_guard_views(st.patches, rule, r);
    REQUIRE(r.views.count[centre] == 2);
    CHECK(static_cast<bool>(r.views.met[centre]) == (sep >= 10.0 && sep <= 45.0));
    rule.views = 3;  // two views never meet K = 3
    tally_guard_views(st.patches, rule, r);
    CHECK_FALSE(r.views.met[centre]);
  }
}

TEST_CASE("multi-view plans: the claim agrees with a brute-force count within 1%", "[multiview]") {
  SensorConstraints s;
  s.max_incidence_deg = 60;
  s.max_range = 4.0;
  Setup st(small_scene(), s, 0.1, 3.0);
  const auto samples = surface_points(st.mesh, 20000, 7);
  const double eps = 1e-4 * st.mesh.bbox.diagonal();
  CameraModel camera;
  for (bool with_camera : {false, true}) {
    for (std::size_t k : {2u, 3u}) {
      CAPTURE(with_camera, k);
      GuardOptions o;
      o.coverage_target = 0.95;
      o.seed = 3;
      o.views.views = k;
      if (with_camera) o.camera = camera;
      const GuardResult r = select_guards(st.kernel, st.space, o);
      REQUIRE(r.views.rule.views == k);
      // The loop meets its target on what it did not give up on.
      const double base = r.total_measure - r.unreachable_measure - r.given_up_area;
      CHECK(r.views.met_area >= 0.95 * base * (1 - 1e-9));
      const CameraModel* cam = with_camera ? &camera : nullptr;
      // Per patch centre: the guards seeing it, counted by hand, against the planner's count.
      std::size_t count_agree = 0, rule_agree = 0;
      for (std::uint32_t i = 0; i < st.patches.count(); ++i) {
        const Patch& p = st.patches.patches[i];
        const auto dirs = brute_views(st.rc, s, p.centre, p.normal, r.guards, cam, eps);
        count_agree += dirs.size() == r.views.count[i];
        rule_agree += brute_rule(dirs, k, 10, 45) == static_cast<bool>(r.views.met[i]);
      }
      CHECK(count_agree >= 0.99 * static_cast<double>(st.patches.count()));
      CHECK(rule_agree >= 0.99 * static_cast<double>(st.patches.count()));
      // Per sample point: the area meeting the rule, counted by hand, against the claim.
      std::size_t met = 0;
      for (const auto& [p, n] : samples)
        met += brute_rule(brute_views(st.rc, s, p, n, r.guards, cam, eps), k, 10, 45);
      const double brute = static_cast<double>(met) / static_cast<double>(samples.size());
      CHECK(brute == Approx(r.views.fraction()).margin(0.01));
      // So does the audit's independent count.
      AuditOptions ao;
      ao.sensor = s;
      ao.samples = 20000;
      ao.coverability_draws = 0;
      ao.views = o.views;
      std::vector<AuditViewpoint> views;
      for (const auto& g : r.guards)
        views.push_back({g.position, with_camera, g.view.yaw_deg, g.view.pitch_deg});
      const AuditResult a = audit_coverage(st.mesh, st.rc, st.space, views, ao);
      REQUIRE(a.views_counted);
      CHECK(a.views_coverage == Approx(r.views.fraction()).margin(0.01));
    }
  }
}

TEST_CASE("multi-view pruning keeps every patch meeting the rule", "[multiview]") {
  SensorConstraints s;
  s.max_incidence_deg = 60;
  s.max_range = 4.0;
  Setup st(small_scene(), s, 0.1, 3.0);
  GuardOptions o;
  o.coverage_target = 0.95;
  o.views.views = 2;
  ImproveOptions none;
  none.prune = false;
  none.merge = false;
  GuardResult r = select_guards(st.kernel, st.space, o, none);
  // Duplicate every guard: each copy is redundant, and pruning must drop one of each pair
  // without losing a patch.
  const std::size_t n = r.guards.size();
  for (std::size_t g = 0; g < n; ++g) r.guards.push_back(r.guards[g]);
  tally_guard_views(st.patches, o.views, r);
  const std::vector<std::uint8_t> met = r.views.met;
  const ViewPruneStats ps = prune_view_guards(st.patches, o.views, r.guards, 0.0, true, false);
  CHECK(ps.pruned >= n);
  tally_guard_views(st.patches, o.views, r);
  for (std::size_t i = 0; i < met.size(); ++i)
    if (met[i]) CHECK(r.views.met[i]);
}

TEST_CASE("K = 1 is the single-view loop, K >= 2 plans are deterministic across threads",
          "[multiview]") {
  SensorConstraints s;
  s.max_incidence_deg = 60;
  s.max_range = 4.0;
  Setup st(small_scene(), s, 0.1, 3.0);
  GuardOptions base;
  base.seed = 11;
  GuardOptions one = base;
  one.views.views = 1;
  one.views.angle_lo_deg = 20, one.views.angle_hi_deg = 25;  // ignored at K = 1
  const GuardResult a = select_guards(st.kernel, st.space, base);
  const GuardResult b = select_guards(st.kernel, st.space, one);
  REQUIRE(a.guards.size() == b.guards.size());
  for (std::size_t g = 0; g < a.guards.size(); ++g)
    CHECK(a.guards[g].position == b.guards[g].position);
  CHECK(a.rays == b.rays);

  GuardOptions three = base;
  three.views.views = 3;
  GuardResult t1, t2;
  {
    ThreadLimit limit(1);
    t1 = select_guards(st.kernel, st.space, three);
  }
  {
    ThreadLimit limit(2);
    t2 = select_guards(st.kernel, st.space, three);
  }
  REQUIRE(t1.guards.size() == t2.guards.size());
  for (std::size_t g = 0; g < t1.guards.size(); ++g)
    CHECK(t1.guards[g].position == t2.guards[g].position);
  CHECK(t1.views.met_area == t2.views.met_area);
  // More views per point need more guards than one.
  CHECK(t1.guards.size() > a.guards.size());
}

// The loop's interface, checked where it is used: the 3D workspace scores one view, and both
// demands fit it; a type without draws is no workspace.
static_assert(SingleViewWorkspace<SurfaceWorkspace>);
static_assert(CoveringDemand<SingleView, SurfaceWorkspace>);
static_assert(CoveringDemand<MultiViewDemand, SurfaceWorkspace>);
static_assert(!CoveringWorkspace<int>);

TEST_CASE("one covering loop: a demand of one view is the single-view loop", "[multiview]") {
  // With exact scoring (no estimate streams) the multi-view demand at K = 1 weighs every patch
  // by its area, as the single view does, so the one loop must pick the same guards in the
  // same order with the same new areas.
  SensorConstraints s;
  s.max_incidence_deg = 60;
  s.max_range = 4.0;
  Setup st(small_scene(), s, 0.1, 3.0);
  const SurfaceWorkspace ws(st.kernel, st.space, CandidateSampling::RayShooting,
                            CandidateScoring::Exact, 5);
  CoveringOptions o;
  o.seed = 5;
  const auto single = run_covering_loop(ws, o);
  std::vector<Vec3> centres;
  for (const auto& p : st.patches.patches) centres.push_back(p.centre);
  MultiViewRule one;
  one.views = 1;
  const auto demand = run_covering_loop(ws, o, {}, MultiViewDemand(one, centres));
  REQUIRE(single.guards.size() > 3);
  REQUIRE(demand.guards.size() == single.guards.size());
  for (std::size_t g = 0; g < single.guards.size(); ++g) {
    CHECK(demand.guards[g].position == single.guards[g].position);
    CHECK(demand.new_measure[g] == single.new_measure[g]);
  }
  CHECK(demand.unreachable == single.unreachable);
  CHECK(std::count(demand.given_up.begin(), demand.given_up.end(), 1) == 0);
}

TEST_CASE("the rule's parameters are checked by name", "[multiview]") {
  MultiViewRule r;
  r.views = 0;
  CHECK_THROWS_WITH(r.validate(), "invalid views_per_point: must be at least 1");
  r.views = 2;
  r.angle_lo_deg = 50, r.angle_hi_deg = 40;
  try {
    r.validate();
    FAIL("accepted");
  } catch (const ParameterError& e) {
    CHECK(e.key() == "triangulation_angle");
  }
}
