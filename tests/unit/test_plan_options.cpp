#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "core/plan_options.hpp"
#include "core/planar/planner.hpp"

using namespace sightline;

namespace {

// The key of the ParameterError `check` throws ("" when it throws none).
std::string refused_key(const std::function<void()>& check) {
  try {
    check();
  } catch (const ParameterError& e) {
    return e.key();
  }
  return "";
}

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace

TEST_CASE("each stage's options name the setting they refuse, and the defaults pass",
          "[plan_options]") {
  CHECK(refused_key([] { PatchOptions{}.validate(); }).empty());
  CHECK(refused_key([] { PatchOptions{-1.0}.validate(); }) == "patch_size");
  CHECK(refused_key([] { PatchOptions{kInfinity}.validate(); }) == "patch_size");

  const auto free_space = [](const std::function<void(FreeSpaceOptions&)>& set) {
    FreeSpaceOptions o;
    set(o);
    return refused_key([&] { o.validate(); });
  };
  CHECK(free_space([](FreeSpaceOptions&) {}).empty());
  CHECK(free_space([](FreeSpaceOptions& o) { o.margin = kNan; }) == "margin");
  CHECK(free_space([](FreeSpaceOptions& o) { o.clearance = kInfinity; }) == "clearance");
  CHECK(free_space([](FreeSpaceOptions& o) { o.voxel_size = -0.1; }) == "voxel_size");
  CHECK(free_space([](FreeSpaceOptions& o) { o.memory_budget = 0; }) == "free_space_memory");
  CHECK(free_space([](FreeSpaceOptions& o) {
          o.workspace = Aabb{Vec3(0, 0, 0), Vec3(1, 1, 0)};  // flat
        }) == "workspace");
  CHECK(free_space([](FreeSpaceOptions& o) { o.min_altitude = kNan; }) == "min_altitude");

  const GuardOptions single_view;
  GuardOptions three_views;
  three_views.views.views = 3;
  CHECK(refused_key([&] { SelectorOptions{}.validate(three_views); }).empty());
  CHECK(refused_key([&] {
          SelectorOptions{GuardMethod::Greedy, 20'000}.validate(three_views);
        }) == "views_per_point");
  CHECK(refused_key([&] {
          SelectorOptions{GuardMethod::Greedy, 0}.validate(single_view);
        }) == "pool");
  CHECK(refused_key([&] {
          SelectorOptions{GuardMethod::Randomized, 0}.validate(single_view);
        }) == "pool");

  RouteOptions<Vec3> route;
  CHECK(refused_key([&] { route.validate(); }).empty());
  route.start = Vec3(0, kNan, 0);
  CHECK(refused_key([&] { route.validate(); }) == "start");
  route.start.reset();
  route.tour_time_limit_s = 0.0;
  CHECK(refused_key([&] { route.validate(); }) == "tour_time_limit");

  ImproveOptions improve;
  CHECK(refused_key([&] { improve.validate(); }).empty());
  improve.resolve_per_round = 0;
  CHECK(refused_key([&] { improve.validate(); }) == "resolve_per_round");

  ReportOptions report;
  CHECK(refused_key([&] { report.validate(); }).empty());
  report.guard_bound_time_s = kInfinity;
  CHECK(refused_key([&] { report.validate(); }) == "guard_bound_time");
}

TEST_CASE("a plan's options check every stage, and the start against the altitude floor",
          "[plan_options]") {
  CHECK(refused_key([] { PlanOptions{}.validate(); }).empty());
  PlanOptions o;
  o.report.guard_bound_time_s = kNan;
  CHECK(refused_key([&] { o.validate(); }) == "guard_bound_time");
  o = PlanOptions{};
  o.improve.resolve_per_round = 0;
  CHECK(refused_key([&] { o.validate(); }) == "resolve_per_round");
  o = PlanOptions{};
  o.free_space.voxel_size = -1.0;
  CHECK(refused_key([&] { o.validate(); }) == "voxel_size");
  o = PlanOptions{};
  o.free_space.min_altitude = 1.0;
  o.route.start = Vec3(0, 0, 1.0);  // on the floor: allowed
  CHECK(refused_key([&] { o.validate(); }).empty());
  o.route.start = Vec3(0, 0, 0.5);
  CHECK(refused_key([&] { o.validate(); }) == "start");

  CHECK(refused_key([] { PlanarPlanOptions{}.validate(); }).empty());
  PlanarPlanOptions p;
  p.pieces.piece_length = -1.0;
  CHECK(refused_key([&] { p.validate(); }) == "patch_size");
  p = PlanarPlanOptions{};
  p.improve.resolve_per_round = 0;
  CHECK(refused_key([&] { p.validate(); }) == "resolve_per_round");
  p = PlanarPlanOptions{};
  p.route.start = Vec2(kInfinity, 0);
  CHECK(refused_key([&] { p.validate(); }) == "start");
}
