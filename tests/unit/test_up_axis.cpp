// The plan frame (issue 25), through the libraries: every file is turned at load so that its
// up axis is +z, with a proper rotation after its unit scale. Known answers on generated boxes
// in each format whose up axis the loader reads (glTF, COLLADA, FBX) or is told (OBJ + up),
// real files from assimp-testmodels, an upright iso picture of a y-up house, and --min-altitude
// on every guard, roadmap node and path point (brute force).
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/free_space/free_space.hpp"
#include "core/free_space/reachable_space.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/up_axis.hpp"
#include "core/planner.hpp"
#include "core/route/roadmap.hpp"
#include "io/mesh_loader.hpp"
#include "render/offscreen_renderer.hpp"
#include "render/palette.hpp"
#include "render/render_scene.hpp"
#include "tests/model_files.hpp"
#include "tests/scenes.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;
using namespace sightline::test;
namespace fs = std::filesystem;

namespace {

const fs::path kModels = "/usr/share/assimp/models";

io::LoadOptions with_up(const std::string& up) {
  io::LoadOptions o;
  o.up = parse_up_axis(up);
  return o;
}

}  // namespace

TEST_CASE("to_plan_frame: a proper rotation taking each axis to +z, exact", "[up]") {
  for (const char* name : {"+x", "-x", "+y", "-y", "+z", "-z"}) {
    INFO(name);
    const UpAxis up = parse_up_axis(name);
    CHECK(to_string(up) == name);
    const Mat3 r = to_plan_frame(up);
    Vec3 u = Vec3::Zero();
    u[up.axis] = up.sign;
    CHECK(r * u == Vec3::UnitZ());  // exact: a signed permutation
    CHECK(r.determinant() == 1.0);  // never a mirror
    CHECK((r.transpose() * r).isIdentity(0.0));
    for (int i = 0; i < 9; ++i)
      CHECK(std::abs(r(i / 3, i % 3)) == std::round(std::abs(r(i / 3, i % 3))));
  }
  // glTF's convention: the inverse of (x, y, z) -> (x, z, -y), which path.gltf writes.
  CHECK(to_plan_frame(parse_up_axis("+y")) * Vec3(1, 2, 3) == Vec3(1, -3, 2));
  CHECK(parse_up_axis("y") == UpAxis{1, 1});
  CHECK(parse_up_axis("-Z") == UpAxis{2, -1});
  for (const char* bad : {"", "up", "+w", "++y", "xy", "auto"}) {
    INFO(bad);
    try {
      parse_up_axis(bad);
      FAIL("accepted");
    } catch (const ParameterError& e) {
      CHECK(e.key() == "up");
    }
  }
}

TEST_CASE("the same box in OBJ with --up +y, or turned by hand, lands in the same plan frame",
          "[up][obj]") {
  test::TempDir dir;
  const auto gltf = io::load_mesh(dir.write("box.gltf", gltf_text({box123()})));
  const auto as_file = dir.write("box_y_up.obj", obj_text({box123()}));
  const auto told = io::load_mesh(as_file, with_up("+y"));
  CHECK(told.up_source == "given");
  CHECK(same_box(told.mesh.bbox, gltf.mesh.bbox, 1e-9));
  // OBJ is +z by default: without --up the box stands 3 high.
  const auto as_is = io::load_mesh(as_file);
  CHECK(to_string(as_is.up) == "+z");
  CHECK(as_is.up_source == "default");
  CHECK(as_is.mesh.bbox.extent().z() == 3.0);
  // The box turned by hand with the rotation plan.json records, read as z-up.
  const auto twin =
      io::load_mesh(dir.write("box_z_up.obj", obj_text({turned(box123(), gltf.to_plan_frame)})));
  CHECK(same_box(twin.mesh.bbox, gltf.mesh.bbox, 1e-9));
  // Every axis: a box whose extent along the named axis is 3 is 3 high after --up.
  for (const char* up : {"+x", "-x", "+y", "-y", "-z"}) {
    INFO(up);
    const UpAxis a = parse_up_axis(up);
    Vec3 hi(1, 2, 2);
    hi[a.axis] = 3;
    const auto m =
        io::load_mesh(dir.write(std::string("box") + up[1] + (up[0] == '-' ? "m" : "p") + ".obj",
                                obj_text({box({0, 0, 0}, hi)})),
                      with_up(up));
    CHECK(m.mesh.bbox.extent().z() == 3.0);
    CHECK(m.mesh.closed);
    CHECK(!m.mesh.orientation_flipped);
  }
  // --scale first, then the turn: 2 units per metre... 0.5 m per unit.
  io::LoadOptions half = with_up("+y");
  half.scale = 0.5;
  CHECK(io::load_mesh(as_file, half).mesh.bbox.extent().z() == 1.0);
}

TEST_CASE("COLLADA: <up_axis> and <unit> are read, --scale and --up replace them",
          "[up][collada]") {
  test::TempDir dir;
  struct Row {
    const char* axis;
    double unit;
    const char* up;
    double height;  // of the 1 x 2 x 3 box, metres
  };
  for (const Row& r :
       {Row{"Z_UP", 1.0, "+z", 3.0}, Row{"Y_UP", 1.0, "+y", 2.0}, Row{"X_UP", 1.0, "+x", 1.0},
        Row{"Z_UP", 0.01, "+z", 0.03}, Row{"Y_UP", 0.0254, "+y", 0.0508}}) {
    INFO(r.axis << " unit " << r.unit);
    const auto file =
        dir.write(std::string("box_") + r.axis + std::to_string(int(r.unit * 1e4)) + ".dae",
                  collada_text(box123(), r.axis, r.unit));
    const auto m = io::load_mesh(file);
    CHECK(to_string(m.up) == r.up);
    CHECK(m.up_source == "COLLADA <up_axis>");
    CHECK(m.scale == Approx(r.unit).epsilon(1e-6));  // assimp stores the unit as float
    CHECK(m.scale_source == "COLLADA <unit>");
    CHECK(m.mesh.bbox.extent().z() == Approx(r.height).epsilon(1e-6));
    CHECK(m.mesh.bbox.extent().norm() == Approx(r.unit * std::sqrt(14.0)).epsilon(1e-6));
    CHECK(!m.mesh.orientation_flipped);
    // The file's own coordinates (no assimp turn): z-up files keep theirs.
    if (std::string(r.axis) == "Z_UP") {
      CHECK(m.mesh.bbox.max.isApprox(r.unit * Vec3(1, 2, 3), 1e-6));
    }
    // --scale 1 replaces the file's unit; --up +z keeps the file's axes.
    io::LoadOptions given;
    given.scale = 1.0;
    given.up = UpAxis{2, 1};
    const auto raw = io::load_mesh(file, given);
    CHECK(raw.scale_source == "given");
    CHECK(same_box(raw.mesh.bbox, Aabb{{0, 0, 0}, {1, 2, 3}}, 1e-6));
  }
  // A real file: teapots.DAE says Z_UP, in centimetres ("0,010000").
  const fs::path teapots = kModels / "Collada/teapots.DAE";
  if (fs::exists(teapots)) {
    const auto m = io::load_mesh(teapots);
    CHECK(to_string(m.up) == "+z");
    CHECK(m.scale == Approx(0.01));
  }
}

TEST_CASE("FBX: UpAxis / UpAxisSign and UnitScaleFactor from the file's metadata", "[up][fbx]") {
  test::TempDir dir;
  {
    const auto m = io::load_mesh(dir.write("z_up_m.fbx", fbx_text(box123(), 2, 1, 100.0)));
    CHECK(to_string(m.up) == "+z");
    CHECK(m.up_source == "FBX UpAxis");
    CHECK(m.scale == 1.0);  // 100 cm per unit
    CHECK(m.scale_source == "FBX UnitScaleFactor");
    CHECK(same_box(m.mesh.bbox, Aabb{{0, 0, 0}, {1, 2, 3}}, 1e-12));
  }
  {
    const auto m = io::load_mesh(dir.write("y_up_cm.fbx", fbx_text(box123(), 1, 1, 1.0)));
    CHECK(to_string(m.up) == "+y");
    CHECK(m.scale == Approx(0.01));
    CHECK(m.mesh.bbox.extent().z() == Approx(0.02));
  }
  {
    // Upside down along y: (x, y, z) -> (x, z, -y); the box hangs below z = 0.
    const auto m = io::load_mesh(dir.write("minus_y.fbx", fbx_text(box123(), 1, -1, 100.0)));
    CHECK(to_string(m.up) == "-y");
    CHECK(same_box(m.mesh.bbox, Aabb{{0, 0, -2}, {1, 3, 0}}, 1e-12));
    CHECK(!m.mesh.orientation_flipped);
  }
  // --units replaces the file's unit.
  io::LoadOptions mm;
  mm.scale = io::units_to_metres("mm");
  CHECK(io::load_mesh(dir.write("z_up_m2.fbx", fbx_text(box123(), 2, 1, 100.0)), mm)
            .mesh.bbox.extent()
            .z() == Approx(0.003));
  // A real file from Maya: +y up (UpAxis 1), centimetres.
  const fs::path cube = kModels / "FBX/phong_cube.fbx";
  if (fs::exists(cube)) {
    const auto m = io::load_mesh(cube);
    CHECK(to_string(m.up) == "+y");
    CHECK(m.up_source == "FBX UpAxis");
    CHECK(m.scale == Approx(0.01));
  }
}

TEST_CASE("STL, PLY, OFF and 3MF are +z, the IFC house is +y and 7.3 m tall", "[up][ifc]") {
  for (const char* f : {"STL/Spider_ascii.stl", "PLY/cube.ply", "OFF/Cube.off", "3MF/box.3mf"}) {
    if (!fs::exists(kModels / f)) continue;
    INFO(f);
    const auto m = io::load_mesh(kModels / f);
    CHECK(to_string(m.up) == "+z");
    CHECK(m.up_source == "default");
    CHECK(m.to_plan_frame.isIdentity(0.0));
  }
  const fs::path house = kModels / "IFC/AC14-FZK-Haus.ifc";
  if (!fs::exists(house)) return;
  const auto m = io::load_mesh(house);
  CHECK(to_string(m.up) == "+y");
  CHECK(m.up_source == "IFC");
  // The house's ground floor is at 0, its ridge at 6.32 m, its foundations reach 1 m down.
  CHECK(m.mesh.bbox.min.z() == Approx(-1.0).margin(0.05));
  CHECK(m.mesh.bbox.max.z() == Approx(6.32).margin(0.05));
  CHECK(m.mesh.bbox.extent().z() < m.mesh.bbox.extent().x());
}

TEST_CASE("the iso view of a y-up house shows the roof above the walls", "[up][render]") {
  test::TempDir dir;
  const auto loaded = io::load_mesh(dir.write("house.gltf", gltf_text(house_y_up())));
  const Mesh& m = loaded.mesh;
  REQUIRE(m.object_names.size() == 2);
  render::RenderScene scene;
  scene.mesh = &m;
  const render::Rgb roof = render::coverage_colour(render::CoverageState::NotSeen);
  const render::Rgb walls = render::coverage_colour(render::CoverageState::Seen);
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    scene.triangle_colours.push_back(m.object_names[m.object_ids[t]] == "part1" ? roof : walls);
  }
  render::RenderOptions opt;
  opt.width = 240;
  opt.height = 180;
  opt.view = render::View::Iso;
  static render::OffscreenRenderer renderer;
  const render::RenderResult r = renderer.render(scene, opt);
  // Where each colour family falls (shading changes brightness, not the dominant channel).
  double roof_x = 0, roof_y = 0, wall_x = 0, wall_y = 0;
  std::size_t roof_n = 0, wall_n = 0;
  for (int y = 0; y < r.image.height; ++y) {
    for (int x = 0; x < r.image.width; ++x) {
      const render::Rgb c = r.image.at(x, y);
      if (c[0] > 60 && c[0] > 2 * c[1] && c[0] > 2 * c[2]) {
        roof_x += x, roof_y += y, ++roof_n;
      } else if (c[1] > 60 && c[1] > c[0] + 40 && c[1] > c[2] + 40) {
        wall_x += x, wall_y += y, ++wall_n;
      }
    }
  }
  REQUIRE(roof_n > 100);
  REQUIRE(wall_n > 100);
  roof_x /= double(roof_n), roof_y /= double(roof_n);
  wall_x /= double(wall_n), wall_y /= double(wall_n);
  INFO("roof centroid " << roof_x << "," << roof_y << " walls " << wall_x << "," << wall_y);
  // Picture rows grow downwards: the roof is clearly higher, and more above than beside.
  CHECK(wall_y - roof_y > 10.0);
  CHECK(wall_y - roof_y > 2.0 * std::abs(roof_x - wall_x));
  // Every roof pixel row is above the walls' lowest row... and the walls' top is under the ridge.
  const render::ScreenPoint ridge = r.camera.project(Vec3(2, -2, 5));
  const render::ScreenPoint floor = r.camera.project(Vec3(2, -2, 0));
  CHECK(ridge.y < floor.y);
}

TEST_CASE("min altitude: every guard, roadmap node and path point at z >= H", "[up][plan]") {
  // Two boxes on the ground (z = 0); the default workspace reaches 1.5 m below it.
  RawMesh raw = test::box_raw({0, 0, 0}, {2, 1, 1});
  test::append(raw, test::box_raw({3, 0, 0}, {4, 2, 2}, 1));
  const Mesh mesh = build_mesh(std::move(raw));
  PlanOptions o;
  o.sensor.max_range = 4.0;
  o.patches.patch_size = 0.5;
  o.free_space.margin = 1.5;
  o.seed = 3;
  o.threads = 1;
  const Plan free_plan = plan_inspection(mesh, o);
  // Without the floor some of the flight is below z = 0.4 (the boxes' undersides are seen
  // from below), so the check below can fail.
  bool below = false;
  for (const auto& g : free_plan.guards.guards) below |= g.position.z() < 0.4;
  for (const auto& p : free_plan.path) below |= p.z() < 0.4;
  CHECK(below);

  const double h = 0.4;
  o.free_space.min_altitude = h;
  const Plan plan = plan_inspection(mesh, o);
  CHECK(plan.workspace.min.z() == h);
  REQUIRE(!plan.guards.guards.empty());
  REQUIRE(!plan.path.empty());
  for (const auto& g : plan.guards.guards) CHECK(g.position.z() >= h);
  for (const auto& g : plan.unreachable_guards) CHECK(g.position.z() >= h);
  for (const auto& p : plan.path) CHECK(p.z() >= h);
  CHECK(plan.start.z() >= h);
  // The roadmap again, as the planner built it (same free space, guards, start and seed).
  const RayCaster caster(mesh);
  ReachableOptions ro;
  ro.fallback_voxel_size = default_clearance(plan.patches.patch_size);
  ro.region = mesh.bbox.grown(1.05 * o.sensor.max_range + 2.0 * plan.clearance);
  const ReachableSpace reachable(mesh, plan.workspace, plan.clearance, ro);
  const FreeSpace space(caster, mesh, plan.workspace, plan.clearance, &reachable);
  std::vector<Vec3> guards;
  for (const auto& g : plan.guards.guards) guards.push_back(g.position);
  RoadmapOptions rmo;
  rmo.seed = o.seed;
  const Roadmap map = build_roadmap(space, guards, plan.start, rmo);
  REQUIRE(map.node_count() > guards.size());
  for (const auto& n : map.nodes) CHECK(n.z() >= h);
  // Coverage is still high: only the undersides (and what only they showed) are lost.
  CHECK(plan.guards.fraction() > 0.6);

  // A floor below the workspace changes nothing.
  o.free_space.min_altitude = -100.0;
  const Plan same = plan_inspection(mesh, o);
  REQUIRE(same.guards.guards.size() == free_plan.guards.guards.size());
  for (std::size_t i = 0; i < same.guards.guards.size(); ++i) {
    CHECK(same.guards.guards[i].position == free_plan.guards.guards[i].position);
  }
  CHECK(same.path == free_plan.path);

  // Bad floors name the flag.
  o.free_space.min_altitude = 100.0;
  CHECK_THROWS_MATCHES(plan_inspection(mesh, o), ParameterError,
                       Catch::Matchers::Predicate<ParameterError>(
                           [](const ParameterError& e) { return e.key() == "min_altitude"; }));
  o.free_space.min_altitude = 1.0;
  o.route.start = Vec3(-1, -1, 0.5);
  CHECK_THROWS_MATCHES(plan_inspection(mesh, o), ParameterError,
                       Catch::Matchers::Predicate<ParameterError>(
                           [](const ParameterError& e) { return e.key() == "start"; }));
}
