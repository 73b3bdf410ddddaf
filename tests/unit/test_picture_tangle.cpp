// Pictures without the tangle: full frusta only for a dozen camera guards, short view rays
// beyond; the iso view turned so a model is not seen edge-on.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/geometry/patches.hpp"
#include "core/planner.hpp"
#include "render/iso_direction.hpp"
#include "render/offscreen_renderer.hpp"
#include "render/plan_picture.hpp"
#include "tests/scenes.hpp"

using namespace sightline;
using namespace sightline::render;

namespace {

Plan camera_plan(const Mesh& mesh, std::size_t guards) {
  Plan plan;
  plan.patches = make_patches(mesh, 0.5);
  plan.guards.covered.assign(plan.patches.count(), 1);
  plan.guards.unreachable.assign(plan.patches.count(), 0);
  plan.camera = CameraModel{};
  for (std::size_t i = 0; i < guards; ++i) {
    Guard g;
    g.position = {3.0 * std::cos(0.5 * double(i)), 3.0 * std::sin(0.5 * double(i)), 1.0};
    g.view.yaw_deg = 10.0 * double(i);
    g.view.pitch_deg = -20.0;
    plan.guards.guards.push_back(g);
  }
  return plan;
}

// A 2 m x 2 m wall standing on the floor, its plane at 45 degrees to x and y (normal
// (1, 1, 0)/sqrt(2)): the classic iso direction (-1, 1, -1) looks along it.
Mesh diagonal_wall() {
  RawMesh raw;
  const Vec3 along = Vec3(1, -1, 0).normalized();
  raw.vertices = {-along, along, -along + Vec3(0, 0, 2), along + Vec3(0, 0, 2)};
  raw.triangles = {{0, 1, 3}, {0, 3, 2}};
  raw.object_names = {"wall"};
  return build_mesh(raw);
}

}  // namespace

TEST_CASE("camera guards draw frusta up to twelve, short view rays beyond", "[render][tangle]") {
  const Mesh mesh = build_mesh(test::box_raw({0, 0, 0}, {1, 1, 1}));
  {
    const Plan plan = camera_plan(mesh, kMaxFrustaDrawn);
    const PlanPicture p(mesh, plan, "box", ColourBy::Coverage, "iso");
    CHECK(p.scene.frusta.size() == kMaxFrustaDrawn);
    CHECK(p.scene.view_outlines.empty());
  }
  const Plan plan = camera_plan(mesh, kMaxFrustaDrawn + 1);
  const PlanPicture p(mesh, plan, "box", ColourBy::Coverage, "iso");
  CHECK(p.scene.frusta.empty());
  REQUIRE(p.scene.view_outlines.size() == kMaxFrustaDrawn + 1);
  const double depth = frustum_marker_length(plan.sensor.max_range, mesh.bbox.diagonal());
  for (std::size_t i = 0; i < p.scene.view_outlines.size(); ++i) {
    const auto& ray = p.scene.view_outlines[i];
    REQUIRE(ray.size() == 2);
    const Guard& g = plan.guards.guards[i];
    CHECK(ray[0] == g.position);
    // Along the optical axis, kViewRayFraction of the frustum's depth.
    const Vec3 d = ray[1] - ray[0];
    CHECK(d.norm() == Approx(kViewRayFraction * depth));
    CHECK(d.normalized().dot(camera_frame(g.view).forward) == Approx(1.0));
  }
}

TEST_CASE("the iso view turns away from edge-on, and keeps the classic view otherwise",
          "[render][tangle]") {
  // A box has no preferred direction among the eight: the classic one stays.
  const Mesh box = build_mesh(test::box_raw({0, 0, 0}, {2, 1, 1}));
  CHECK(widest_iso_forward(box).isApprox(default_iso_forward()));
  CHECK(widest_iso_forward(Mesh{}).isApprox(default_iso_forward()));

  const Mesh wall = diagonal_wall();
  CHECK(projected_area(wall, default_iso_forward()) == Approx(0.0).margin(1e-9));
  const Vec3 d = widest_iso_forward(wall);
  CHECK(d.norm() == Approx(1.0));
  CHECK(d.z() == Approx(default_iso_forward().z()));  // the same elevation
  // Face-on as far as the elevation allows: |n . d| = cos(35.26 deg) = sqrt(2/3).
  CHECK(std::abs(d.dot(Vec3(1, 1, 0).normalized())) == Approx(std::sqrt(2.0 / 3.0)));
  CHECK(projected_area(wall, d) == Approx(4.0 * std::sqrt(2.0 / 3.0)));

  // Drawn: the wall fills far more of the picture along the chosen direction.
  OffscreenRenderer renderer;
  RenderScene scene;
  scene.mesh = &wall;
  const auto wall_pixels = [&](const Vec3& forward) {
    RenderOptions ro{320, 240, View::Iso, 1};
    ro.iso_forward = forward;
    const Image img = renderer.render(scene, ro).image;
    long n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) n += img.at(x, y) != kBackground ? 1 : 0;
    return n;
  };
  CHECK(wall_pixels(d) > 20 * wall_pixels(default_iso_forward()));
}
