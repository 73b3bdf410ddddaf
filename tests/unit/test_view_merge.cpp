// The multi-view local search after the loop (core/guards/view_merge.hpp): on a small scene,
// with and without a camera, for K = 2 and 3, the rule recomputed from scratch (fresh visible
// sets of the guards out, every patch's views and pairs counted again) keeps every patch that
// met it before, or at least the floor's area; the guard count never rises; the result is the
// same on 1 and 2 threads; duplicated guards all go.
#include <catch2/catch.hpp>

#include <algorithm>

#include "core/camera/frustum.hpp"
#include "core/camera/orientation_choice.hpp"
#include "core/guards/guard_selection.hpp"
#include "core/guards/surface_workspace.hpp"
#include "core/guards/view_demand.hpp"
#include "core/guards/view_merge.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"
#include "tests/scenes.hpp"
#include "tests/setup.hpp"

using namespace sightline;

namespace {

using test::Setup;

RawMesh merge_scene() {
  RawMesh raw = test::box_raw({0, 0, 0}, {1, 1, 1});
  test::append(raw, test::box_raw({2, 0.5, 0}, {3, 1.5, 1}));
  test::append(raw, test::box_raw({0.5, 2.5, 0}, {1.5, 3.5, 2}));
  return raw;
}

SensorConstraints sensor() {
  SensorConstraints s;
  s.max_incidence_deg = 60;
  s.max_range = 4.0;
  return s;
}

// Full visible sets of poses, from scratch.
std::vector<std::vector<std::uint32_t>> sets_of(const Setup& st, std::span<const Pose> poses,
                                                const CameraModel* camera) {
  std::vector<Vec3> positions;
  std::vector<Frustum> views;
  for (const Pose& p : poses) {
    positions.push_back(p.position);
    if (camera) views.emplace_back(p, *camera);
  }
  return st.kernel.visible_from_each(positions, nullptr, nullptr, views);
}

// A pool of viewpoints drawn around patches by area (as the loop draws), aimed at the
// drawn-for patch with a camera, with full visible sets.
std::vector<PoolView> draw_pool(const Setup& st, std::size_t count, const CameraModel* camera) {
  std::vector<Pose> poses;
  Rng rng(17);
  const auto& patches = st.patches.patches;
  while (poses.size() < count) {
    const auto p = static_cast<std::uint32_t>(rng.uniform() * static_cast<double>(patches.size()));
    Pose pose;
    if (!draw_candidate(st.kernel, st.space, p, CandidateSampling::RayShooting, rng, pose.position))
      continue;
    if (camera) {
      const Vec3 to = patches[p].centre - pose.position;
      if (!can_view(*camera, to)) continue;
      pose.view = orientation_grid(*camera, to).front();
    }
    poses.push_back(pose);
  }
  auto sets = sets_of(st, poses, camera);
  std::vector<PoolView> pool;
  for (std::size_t i = 0; i < poses.size(); ++i) pool.push_back({poses[i], std::move(sets[i])});
  return pool;
}

// The rule per patch for guards, from fresh visible sets.
ViewCoverage rule_of(const Setup& st, const MultiViewRule& rule, const std::vector<Guard>& guards,
                     const CameraModel* camera) {
  std::vector<Pose> poses;
  for (const auto& g : guards) poses.push_back({g.position, g.view});
  const auto sets = sets_of(st, poses, camera);
  std::vector<Vec3> centres, positions;
  std::vector<double> area;
  for (const auto& p : st.patches.patches) {
    centres.push_back(p.centre);
    area.push_back(p.area);
  }
  std::vector<std::span<const std::uint32_t>> seen;
  for (std::size_t g = 0; g < guards.size(); ++g) {
    positions.push_back(guards[g].position);
    seen.emplace_back(sets[g]);
  }
  return tally_views(rule, centres, area, positions, seen);
}

// The loop's guards alone (no re-solve, no search), with full visible sets.
GuardResult loop_guards(const Setup& st, std::size_t k, const CameraModel* camera) {
  GuardOptions o;
  o.coverage_target = 0.95;
  o.seed = 3;
  o.views.views = k;
  if (camera) o.camera = *camera;
  ImproveOptions no_merge;
  no_merge.merge = false;
  return select_guards(st.kernel, st.space, o, no_merge);
}

}  // namespace

TEST_CASE("the multi-view search keeps the rule (or the floor) and never adds guards",
          "[multiview][view_merge]") {
  Setup st(merge_scene(), sensor(), 0.1, 3.0);
  const CameraModel camera;
  for (bool with_camera : {false, true}) {
    const CameraModel* cam = with_camera ? &camera : nullptr;
    const auto pool = draw_pool(st, 300, cam);
    for (std::size_t k : {2u, 3u}) {
      CAPTURE(with_camera, k);
      const GuardResult loop = loop_guards(st, k, cam);
      const MultiViewRule rule = loop.views.rule;
      const ViewCoverage before = rule_of(st, rule, loop.guards, cam);
      REQUIRE(before.met_area > 0.5 * before.total_area);
      std::vector<std::uint8_t> none(st.patches.count(), 0);
      // Floor = the area meeting the rule before: the search may trade patches but not area.
      // Floor = 0.9 of it: the slack lets guards go.
      for (double share : {1.0, 0.9}) {
        CAPTURE(share);
        std::vector<Guard> guards = loop.guards;
        const double floor = share * before.met_area;
        ViewMergeOptions vo;
        vo.seed = 5;
        const ViewMergeStats vs =
            merge_view_guards(st.kernel, st.space, cam, rule, floor, none, 0.95, pool, vo, guards);
        CHECK(vs.before == loop.guards.size());
        CHECK(vs.after == guards.size());
        CHECK(guards.size() <= loop.guards.size());
        // The guards out, judged from scratch.
        const ViewCoverage after = rule_of(st, rule, guards, cam);
        bool every_patch_kept = true;
        for (std::size_t i = 0; i < before.met.size(); ++i)
          every_patch_kept = every_patch_kept && (!before.met[i] || after.met[i]);
        CHECK((every_patch_kept || after.met_area >= floor * (1 - 1e-9)));
        CHECK(after.met_area >= floor * (1 - 1e-9));
        // The visible sets written back are the guards' full sets.
        std::vector<Pose> poses;
        for (const auto& g : guards) poses.push_back({g.position, g.view});
        const auto sets = sets_of(st, poses, cam);
        for (std::size_t g = 0; g < guards.size(); ++g) CHECK(guards[g].seen == sets[g]);
        if (share < 1.0) CHECK(guards.size() < loop.guards.size());
      }
    }
  }
}

TEST_CASE("the multi-view search drops duplicated guards and is the same on 1 and 2 threads",
          "[multiview][view_merge]") {
  Setup st(merge_scene(), sensor(), 0.1, 3.0);
  const CameraModel camera;
  const auto pool = draw_pool(st, 200, &camera);
  const GuardResult loop = loop_guards(st, 3, &camera);
  const MultiViewRule rule = loop.views.rule;
  std::vector<Guard> twice = loop.guards;
  for (const auto& g : loop.guards) twice.push_back(g);
  const double met = rule_of(st, rule, loop.guards, &camera).met_area;
  std::vector<std::uint8_t> none(st.patches.count(), 0);
  std::vector<Guard> one = twice, two = twice;
  ViewMergeOptions vo;
  vo.seed = 9;
  ViewMergeStats s1, s2;
  {
    ThreadLimit limit(1);
    s1 = merge_view_guards(st.kernel, st.space, &camera, rule, met, none, 0.95, pool, vo, one);
  }
  {
    ThreadLimit limit(2);
    s2 = merge_view_guards(st.kernel, st.space, &camera, rule, met, none, 0.95, pool, vo, two);
  }
  // Every copy is redundant: at least one of each pair goes.
  CHECK(one.size() <= loop.guards.size());
  CHECK(s1.dropped >= loop.guards.size());
  REQUIRE(one.size() == two.size());
  for (std::size_t g = 0; g < one.size(); ++g) {
    CHECK(one[g].position == two[g].position);
    CHECK(one[g].view.yaw_deg == two[g].view.yaw_deg);
    CHECK(one[g].view.pitch_deg == two[g].view.pitch_deg);
  }
  CHECK(s1.merges == s2.merges);
  CHECK(s1.moves == s2.moves);
  CHECK(s1.rays == s2.rays);
}

TEST_CASE("multi-view plans: the search after greedy multicover keeps the target",
          "[multiview][view_merge]") {
  // Through select_guards: the plan's guards are the search's, no more than greedy's, and the
  // rule still meets the target on what the loop did not give up on.
  Setup st(merge_scene(), sensor(), 0.1, 3.0);
  GuardOptions o;
  o.coverage_target = 0.95;
  o.seed = 3;
  o.views.views = 3;
  const GuardResult r = select_guards(st.kernel, st.space, o);
  REQUIRE(r.multicover.pool > 0);
  REQUIRE(r.view_merge.before > 0);
  CHECK(r.view_merge.before ==
        (r.multicover.used ? r.multicover.greedy_guards : r.multicover.loop_guards));
  CHECK(r.guards.size() == r.view_merge.after);
  CHECK(r.view_merge.after <= r.view_merge.before);
  const double base = r.total_measure - r.unreachable_measure - r.given_up_area;
  CHECK(r.views.met_area >= 0.95 * base * (1 - 1e-9));
}
