// The camera: frame, frustum, orientation choice under gimbal limits, optics and GSD, and
// planning with poses (known answers, brute force, properties).
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "core/camera/frustum.hpp"
#include "core/camera/optics.hpp"
#include "core/camera/orientation_choice.hpp"
#include "core/error.hpp"
#include "core/free_space/free_space.hpp"
#include "core/geometry/patches.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/visibility.hpp"
#include "core/guards/guard_selection.hpp"
#include "core/parallel.hpp"
#include "core/planner.hpp"
#include "core/random.hpp"
#include "io/camera_file.hpp"
#include "io/path_export.hpp"
#include "io/plan_json.hpp"
#include "tests/brute_force.hpp"
#include "tests/scenes.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;

namespace {

const std::filesystem::path kSource = SIGHTLINE_SOURCE_DIR;

CameraModel camera(double h, double v) {
  CameraModel c;
  c.fov_h_deg = h;
  c.fov_v_deg = v;
  return c;
}

double area_of(const PatchSet& patches, const std::vector<std::uint32_t>& ids) {
  double a = 0.0;
  for (auto id : ids) a += patches.patches[id].area;
  return a;
}

// Runs the covering loop over the 3D workspace and records, per guard, the round's patch.
struct RecordingWorkspace : SurfaceWorkspace {
  using SurfaceWorkspace::SurfaceWorkspace;
  mutable std::vector<std::pair<std::uint32_t, Pose>> rounds;
  std::size_t choose(std::span<Pose> cands, std::uint32_t target, const PatchMask& guarded,
                     std::vector<std::uint32_t>& seen, double& score, LoopCounters& c) const {
    const std::size_t best = SurfaceWorkspace::choose(cands, target, guarded, seen, score, c);
    if (best < cands.size()) rounds.emplace_back(target, cands[best]);
    return best;
  }
};

// A plane of half-size 6 at z = 0, patches of `patch` metres, any incidence.
struct PlaneKernel {
  Mesh plane = build_mesh(test::plane_raw(6.0, 0.0, 4));
  RayCaster rc{plane};
  PatchSet patches;
  VisibilityKernel k;
  static SensorConstraints any_incidence() {
    SensorConstraints s;
    s.max_incidence_deg = 90;
    return s;
  }
  explicit PlaneKernel(double patch)
      : patches(make_patches(plane, patch)), k(rc, patches, any_incidence()) {}
};

}  // namespace

TEST_CASE("the camera frame follows the documented formula and is orthonormal", "[camera]") {
  for (double yaw : {-170.0, -45.0, 0.0, 30.0, 90.0, 180.0}) {
    for (double pitch : {-90.0, -40.0, 0.0, 25.0, 90.0}) {
      const CameraFrame f = camera_frame({yaw, pitch});
      const double y = deg_to_rad(yaw), p = deg_to_rad(pitch);
      CHECK((f.forward - Vec3(std::cos(p) * std::cos(y), std::cos(p) * std::sin(y), std::sin(p)))
                .norm() < 1e-12);
      CHECK((f.right - Vec3(std::sin(y), -std::cos(y), 0)).norm() < 1e-12);
      CHECK(std::abs(f.forward.dot(f.right)) < 1e-12);
      CHECK(std::abs(f.up.norm() - 1.0) < 1e-12);
      CHECK(f.up.z() >= -1e-12);  // roll 0: up never points below the horizon
      if (std::abs(pitch) < 90.0) {
        const Orientation back = orientation_towards(f.forward);
        CHECK(back.pitch_deg == Approx(pitch).margin(1e-9));
        CHECK(std::abs(wrap_yaw_deg(back.yaw_deg - yaw)) < 1e-9);
      }
    }
  }
  CHECK((camera_frame({0, -90}).forward - Vec3(0, 0, -1)).norm() < 1e-12);
}

TEST_CASE("5 m above a plane looking down, a 60 x 40 camera sees the 2*5*tan30 x 2*5*tan20 "
          "rectangle",
          "[camera][visibility]") {
  const PlaneKernel scene(0.03);
  const RayCaster& rc = scene.rc;
  const PatchSet& patches = scene.patches;
  const VisibilityKernel& k = scene.k;
  const CameraModel cam = camera(60, 40);
  const Vec3 v(0, 0, 5);
  const double expected = (2 * 5 * std::tan(deg_to_rad(30))) * (2 * 5 * std::tan(deg_to_rad(20)));
  for (double yaw : {0.0, 90.0, 37.0}) {
    const Frustum view({v, {yaw, -90}}, cam);
    std::vector<std::uint32_t> seen;
    k.visible_from(view, seen);
    INFO("yaw " << yaw);
    CHECK(area_of(patches, seen) == Approx(expected).epsilon(0.01));
    // Every seen patch passes the single-patch test, and the batched path agrees.
    for (std::size_t i = 0; i < seen.size(); i += 97) CHECK(k.sees(view, seen[i]));
    const std::vector<Vec3> at = {v};
    const std::vector<Frustum> views = {view};
    CHECK(k.visible_from_each(at, nullptr, nullptr, views)[0] == seen);
  }
  // Brute force: area-uniform points on the plane, the frustum inequalities and plain rays.
  const CameraFrame f = camera_frame({0, -90});
  Rng rng(7);
  int inside = 0;
  const int n = 400000;
  for (int i = 0; i < n; ++i) {
    const Vec3 q(-6 + 12 * rng.uniform(), -6 + 12 * rng.uniform(), 0.0);
    const Vec3 d = q - v;
    const double depth = d.dot(f.forward);
    if (depth > 0 && std::abs(d.dot(f.right)) <= std::tan(deg_to_rad(30)) * depth &&
        std::abs(d.dot(f.up)) <= std::tan(deg_to_rad(20)) * depth &&
        !rc.occluded(q + Vec3(0, 0, 1e-4), v))
      ++inside;
  }
  CHECK(144.0 * inside / n == Approx(expected).epsilon(0.01));
}

TEST_CASE("a camera looking away from the surface sees nothing", "[camera][visibility]") {
  const PlaneKernel scene(0.1);
  const auto& patches = scene.patches;
  const auto& k = scene.k;
  const CameraModel cam = camera(60, 40);
  std::vector<std::uint32_t> seen;
  k.visible_from(Vec3(0, 0, 5), seen);
  CHECK(seen.size() == patches.count());  // omnidirectional: everything
  for (double pitch : {90.0, 30.0, 0.0}) {
    // Level at 5 m the plane starts 5 / tan 20 = 13.7 m ahead, beyond its 6 m half-size.
    k.visible_from(Frustum({{0, 0, 5}, {45, pitch}}, cam), seen);
    CHECK(seen.empty());
  }
}

TEST_CASE("chosen orientations keep the target in view and never leave the gimbal limits",
          "[camera]") {
  Rng rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    CameraModel cam = camera(20 + 140 * rng.uniform(), 20 + 140 * rng.uniform());
    cam.pitch_min_deg = -90 + 60 * rng.uniform();
    cam.pitch_max_deg = cam.pitch_min_deg + (90 - cam.pitch_min_deg) * rng.uniform();
    if (trial % 3 == 0) cam.fixed_yaw_deg = -180 + 360 * rng.uniform();
    const Vec3 target(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5);
    std::vector<Vec3> offsets;
    std::vector<double> weights;
    for (int i = 0; i < 50; ++i) {
      offsets.emplace_back(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5);
      weights.push_back(rng.uniform());
    }
    const auto o = best_orientation(cam, target, offsets, weights);
    CHECK(o.has_value() == can_view(cam, target));
    if (!o) continue;
    CHECK(o->pitch_deg >= cam.pitch_min_deg);
    CHECK(o->pitch_deg <= cam.pitch_max_deg);
    if (cam.fixed_yaw_deg) CHECK(std::abs(wrap_yaw_deg(o->yaw_deg - *cam.fixed_yaw_deg)) < 1e-9);
    CHECK(Frustum({Vec3::Zero(), *o}, cam).contains_offset(target));
  }
  // Straight up needs pitch 90 - V/2 = 59 degrees; the default gimbal stops at 30.
  CHECK_FALSE(can_view(camera(84, 62), Vec3(0, 0, 1)));
  CHECK(can_view(camera(84, 62), Vec3(0, 0, -1)));
  // A target at the edge of reach: 30 + 31 = 61 degrees up is visible, 62 is not.
  CHECK(can_view(camera(84, 62), Vec3(1, 0, std::tan(deg_to_rad(60.5)))));
  CHECK_FALSE(can_view(camera(84, 62), Vec3(1, 0, std::tan(deg_to_rad(61.5)))));
}

TEST_CASE("the best orientation beats aiming at the target when area lies to one side",
          "[camera]") {
  // Target straight ahead (level), ten heavy points 30 degrees to its left (+y side): a 60 degree
  // FOV aimed at the target misses them, the best orientation turns to hold both.
  const CameraModel cam = camera(60, 40);
  const Vec3 target(1, 0, 0);
  std::vector<Vec3> offsets(10, Vec3(std::cos(deg_to_rad(40)), std::sin(deg_to_rad(40)), 0));
  std::vector<double> weights(10, 1.0);
  const auto o = best_orientation(cam, target, offsets, weights);
  REQUIRE(o);
  const Frustum view({Vec3::Zero(), *o}, cam);
  CHECK(view.contains_offset(target));
  CHECK(view.contains_offset(offsets[0]));
  CHECK_FALSE(Frustum({Vec3::Zero(), {0, 0}}, cam).contains_offset(offsets[0]));
}

TEST_CASE("optics give the FOV and the GSD range, the shipped camera files load", "[camera][gsd]") {
  // DJI Phantom 4 Pro: 13.2 x 8.8 mm, 8.8 mm, 5472 x 3648 px. Pixel pitch 13.2 / 5472 mm; GSD at
  // D metres = D * 1000 * pitch / f mm: 27.4 mm at 100 m (DJI: 2.74 cm/px). 1 mm/px at 3.648 m.
  const Optics o = io::read_camera_file(kSource / "scenes/camera_phantom4pro.toml");
  CHECK(o.fov_h_deg() == Approx(rad_to_deg(2 * std::atan(0.75))));
  CHECK(o.fov_v_deg() == Approx(rad_to_deg(2 * std::atan(0.5))));
  CHECK(o.gsd_at(100.0) == Approx(100.0 * 1000.0 * (13.2 / 5472) / 8.8));
  CHECK(o.gsd_at(100.0) == Approx(27.4).epsilon(0.002));
  CHECK(o.range_for_gsd(1.0) == Approx(8.8 / (13.2 / 5472) / 1000.0));
  CHECK(o.range_for_gsd(1.0) == Approx(3.648));
  CHECK(o.gsd_at(o.range_for_gsd(2.5)) == Approx(2.5));
  // Non-square pixels: the coarser pitch decides (GSD must hold in both directions).
  Optics skew = o;
  skew.image_height_px = 1824;  // vertical pitch doubles
  CHECK(skew.range_for_gsd(1.0) == Approx(o.range_for_gsd(1.0) / 2));
  const Optics basler = io::read_camera_file(kSource / "scenes/camera_basler_ace_imx264.toml");
  CHECK(basler.sensor_width_mm / basler.image_width_px == Approx(0.00345));
  CHECK(basler.range_for_gsd(0.5) == Approx(0.5 * 16.0 / 0.00345 / 1000.0));

  const test::TempDir dir;
  CHECK_THROWS_AS(io::read_camera_file(dir.write("bad.toml", "sensor_width_mm = 13.2\n")),
                  InputError);
  CHECK_THROWS_AS(io::read_camera_file(dir.write(
                      "neg.toml", "sensor_width_mm = -1\nsensor_height_mm = 1\nfocal_length_mm = "
                                  "1\nimage_width_px = 1\nimage_height_px = 1\n")),
                  InputError);
  CHECK_THROWS_AS(io::read_camera_file(dir.path() / "missing.toml"), InputError);
}

TEST_CASE("bad camera parameters are rejected with the setting's key", "[camera]") {
  auto key_of = [](const CameraModel& c) {
    try {
      c.validate();
    } catch (const ParameterError& e) {
      return e.key();
    }
    return std::string();
  };
  CHECK(key_of(camera(0, 40)) == "fov");
  CHECK(key_of(camera(60, 180)) == "fov");
  CameraModel c = camera(60, 40);
  c.pitch_min_deg = 10;
  c.pitch_max_deg = -10;
  CHECK(key_of(c) == "pitch_range");
  c = camera(60, 40);
  c.pitch_min_deg = -100;
  CHECK(key_of(c) == "pitch_range");
  CHECK(key_of(camera(60, 40)).empty());
}

TEST_CASE("a narrow camera on a cube reaches the target, each guard sees its round's patch",
          "[camera][guards]") {
  SensorConstraints s;
  s.max_incidence_deg = 60;
  s.max_range = 3.0;
  const Mesh mesh = build_mesh(test::box_raw({0, 0, 0}, {1, 1, 1}));
  const RayCaster rc(mesh);
  const PatchSet patches = make_patches(mesh, 0.05);
  const FreeSpace space(rc, mesh, mesh.bbox.grown(2.0), 0.0);
  const VisibilityKernel kernel(rc, patches, s);
  CameraModel cam = camera(40, 30);
  cam.pitch_min_deg = -90;
  cam.pitch_max_deg = 90;  // the bottom face needs a camera that looks up
  const RecordingWorkspace ws(kernel, space, CandidateSampling::RayShooting,
                              CandidateScoring::Exact, 1, &cam);
  CoveringOptions co;
  co.coverage_target = 0.95;
  const auto loop = run_covering_loop(ws, co);
  REQUIRE(ws.rounds.size() == loop.guards.size());
  for (const auto& [patch, pose] : ws.rounds) CHECK(kernel.sees(Frustum(pose, cam), patch));

  GuardOptions o;
  o.coverage_target = 0.95;
  o.camera = cam;
  const GuardResult r = select_guards(kernel, space, o);
  CHECK(r.status == CoverageStatus::Complete);
  CHECK(r.fraction() >= 0.95 - 1e-9);
  // A gimbal that cannot look up (-90..0, so at most 15 degrees above the horizon in view)
  // cannot see the bottom face within 60 degrees of incidence: it is unreachable.
  o.camera->pitch_max_deg = 0;
  const GuardResult limited = select_guards(kernel, space, o);
  CHECK(limited.status == CoverageStatus::Partial);
  CHECK(limited.unreachable_measure > 0.0);
  for (std::size_t i = 0; i < patches.count(); ++i) {
    if (patches.patches[i].normal.z() < -0.5) CHECK_FALSE(limited.covered[i]);
  }
  for (const auto& g : limited.guards) {
    CHECK(g.view.pitch_deg >= -90.0);
    CHECK(g.view.pitch_deg <= 0.0);
  }
}

TEST_CASE("claimed camera coverage matches a brute-force count with the frustum within 1%",
          "[camera][guards]") {
  SensorConstraints s;
  s.max_incidence_deg = 60;
  s.max_range = 3.0;
  RawMesh raw = test::box_raw({0, 0, 0}, {1, 1, 1});
  test::append(raw, test::box_raw({2, 0.5, 0}, {3, 1.5, 1}));
  const Mesh mesh = build_mesh(std::move(raw));
  const RayCaster rc(mesh);
  const PatchSet patches = make_patches(mesh, 0.05);
  const FreeSpace space(rc, mesh, mesh.bbox.grown(2.0), 0.0);
  const VisibilityKernel kernel(rc, patches, s);
  GuardOptions o;
  o.coverage_target = 0.9;
  o.seed = 3;
  o.camera = camera(84, 62);
  auto run = [&](std::size_t threads) {
    ThreadLimit limit(threads);
    return select_guards(kernel, space, o);
  };
  const GuardResult r = run(2);
  std::vector<Vec3> positions;
  std::vector<Orientation> views;
  for (const auto& g : r.guards) positions.push_back(g.position), views.push_back(g.view);
  const double brute =
      test::brute_force_coverage(mesh, rc, positions, s, 40000, 99, &*o.camera, &views);
  CHECK(brute == Approx(r.fraction()).margin(0.01));
  // Same poses on 1 thread.
  const GuardResult one = run(1);
  REQUIRE(one.guards.size() == r.guards.size());
  for (std::size_t i = 0; i < r.guards.size(); ++i) {
    CHECK(one.guards[i].position == r.guards[i].position);
    CHECK(one.guards[i].view.yaw_deg == r.guards[i].view.yaw_deg);
    CHECK(one.guards[i].view.pitch_deg == r.guards[i].view.pitch_deg);
  }
}

TEST_CASE("plan.json carries the camera only when there is one", "[camera][io]") {
  const Mesh mesh = build_mesh(test::box_raw({0, 0, 0}, {1, 1, 1}));
  PlanOptions o;
  o.sensor.max_range = 3.0;
  o.patches.patch_size = 0.1;
  o.free_space.margin = 1.5;
  const Plan omni = plan_inspection(mesh, o);
  const auto j = io::plan_to_json(mesh, omni, o, {"cube", 1.0, 0.0});
  CHECK_FALSE(j["constraints"].contains("fov_h_deg"));
  CHECK_FALSE(j["guards"][0].contains("yaw_deg"));
  CHECK(io::guards_to_csv(omni).rfind("id,x,y,z,new_area,seen_area\n", 0) == 0);
  CHECK(io::path_to_gltf(omni).find("\"cameras\"") == std::string::npos);

  o.guards.camera = camera(84, 62);
  const Plan cam = plan_inspection(mesh, o);
  const auto k = io::plan_to_json(mesh, cam, o, {"cube", 1.0, 0.0});
  CHECK(k["constraints"]["fov_h_deg"] == 84.0);
  CHECK(k["constraints"]["pitch_range_deg"] == nlohmann::json::array({-90.0, 30.0}));
  CHECK(k["constraints"]["gsd_mm_per_px"].is_null());
  for (std::size_t i = 0; i < cam.guards.guards.size(); ++i) {
    const auto& g = k["guards"][i];
    const CameraFrame f = camera_frame({g["yaw_deg"], g["pitch_deg"]});
    CHECK(g["direction"][2].get<double>() == Approx(f.forward.z()));
    CHECK(g["pitch_deg"].get<double>() <= 30.0);
  }
  CHECK(io::guards_to_csv(cam).rfind("id,x,y,z,new_area,seen_area,yaw_deg,pitch_deg\n", 0) == 0);
  CHECK(io::path_to_csv(cam).rfind("x,y,z,is_guard,guard_id,yaw_deg,pitch_deg\n", 0) == 0);
  const auto gltf = nlohmann::json::parse(io::path_to_gltf(cam));
  CHECK(gltf["cameras"].size() == 1);
  CHECK(gltf["nodes"].size() == 1 + cam.guards.guards.size());
  // A camera node's -z axis is the guard's view direction (in glTF's y-up frame).
  const auto& q = gltf["nodes"][1]["rotation"];
  const Eigen::Quaterniond rot(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(),
                               q[2].get<double>());
  const Vec3 f = camera_frame(cam.guards.guards[0].view).forward;
  CHECK((rot * Vec3(0, 0, -1) - Vec3(f.x(), f.z(), -f.y())).norm() < 1e-9);
}
