// The plan frame (issue 25), through the CLI: `info` in the plan frame, a y-up plan and its
// z-up twin, an independent audit that applies plan.json's input.to_plan_frame to the file,
// and missions that refuse to fly below the origin.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/audit/coverage_audit.hpp"
#include "core/free_space/free_space.hpp"
#include "core/free_space/reachable_space.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/up_axis.hpp"
#include "io/mesh_loader.hpp"
#include "io/plan_reader.hpp"
#include "io/viewpoints_file.hpp"
#include "tests/cli_run.hpp"
#include "tests/model_files.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;
using namespace sightline::test;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string plan_args(const fs::path& mesh, const fs::path& out) {
  return "plan " + test::shell_quote(mesh.string()) + " -o " + test::shell_quote(out.string()) +
         " --no-render --threads 1 --patch-size 0.6 --margin 1.5 --max-range 5 --audit-points "
         "4000 --no-guard-bound";
}

}  // namespace

TEST_CASE("a glTF box 1 x 2 x 3 is +y up: height 2, and info says so", "[up][gltf]") {
  test::TempDir dir;
  const auto file = dir.write("box.gltf", gltf_text({box123()}));
  const auto loaded = io::load_mesh(file);
  CHECK(to_string(loaded.up) == "+y");
  CHECK(loaded.up_source == "glTF");
  CHECK(loaded.scale == 1.0);
  // (x, y, z) -> (x, -z, y): x in [0, 1], y in [-3, 0], z in [0, 2].
  CHECK(same_box(loaded.mesh.bbox, Aabb{{0, -3, 0}, {1, 0, 2}}, 1e-12));
  CHECK(loaded.mesh.closed);
  CHECK(!loaded.mesh.orientation_flipped);  // a rotation keeps the outward winding
  CHECK(loaded.to_plan_frame == to_plan_frame(UpAxis{1, 1}));

  const auto info = test::run_cli("info --json " + test::shell_quote(file.string()), false);
  REQUIRE(info.exit_code == 0);
  const json j = json::parse(info.output);
  CHECK(j["up"] == "+y");
  CHECK(j["height"].get<double>() == Approx(2.0).margin(1e-12));
  CHECK(j["bbox"]["max"][2].get<double>() - j["bbox"]["min"][2].get<double>() ==
        Approx(2.0).margin(1e-12));
  CHECK(matrix_of(j["to_plan_frame"]) == to_plan_frame(UpAxis{1, 1}));
  // --up +z keeps the file's frame: the box stands 3 high.
  const auto as_is =
      test::run_cli("info --json --up +z " + test::shell_quote(file.string()), false);
  REQUIRE(as_is.exit_code == 0);
  CHECK(json::parse(as_is.output)["height"].get<double>() == Approx(3.0).margin(1e-12));
  const auto text = test::run_cli("info " + test::shell_quote(file.string()), false);
  CHECK(text.output.find("up:                   +y (glTF)") != std::string::npos);
  CHECK(text.output.find("height:               2 m") != std::string::npos);
}

TEST_CASE("a y-up plan and its z-up twin: same coverage, guards related by to_plan_frame",
          "[up][plan]") {
  test::TempDir dir;
  const std::vector<Shape> house = house_y_up();
  const auto y_up = dir.write("house.gltf", gltf_text(house));
  REQUIRE(test::run_cli(plan_args(y_up, dir.path() / "y"), true).exit_code == 0);
  const json py = read_json(dir.path() / "y/plan.json");
  CHECK(py["input"]["up"] == "+y");
  CHECK(py["input"]["up_source"] == "glTF");
  const Mat3 r = matrix_of(py["input"]["to_plan_frame"]);
  CHECK(r == to_plan_frame(UpAxis{1, 1}));
  // The twin: the file's vertices turned by the recorded rotation, read as z-up OBJ.
  std::vector<Shape> twin;
  for (const auto& s : house) twin.push_back(turned(s, r));
  const auto z_up = dir.write("house_z.obj", obj_text(twin));
  REQUIRE(test::run_cli(plan_args(z_up, dir.path() / "z"), true).exit_code == 0);
  const json pz = read_json(dir.path() / "z/plan.json");
  CHECK(pz["input"]["up"] == "+z");
  const double cy = py["coverage"]["fraction"].get<double>();
  const double cz = pz["coverage"]["fraction"].get<double>();
  CHECK(std::abs(cy - cz) <= 0.01);
  CHECK(py["workspace"] == pz["workspace"]);
  // Guards in the file's frame are the plan's guards turned back (R^T); the twin's file frame
  // is the plan frame, so mapped back both give the glTF file's coordinates for the same set.
  REQUIRE(py["guards"].size() == pz["guards"].size());
  for (std::size_t i = 0; i < py["guards"].size(); ++i) {
    const auto& a = py["guards"][i]["position"];
    const auto& b = pz["guards"][i]["position"];
    const Vec3 ga(a[0], a[1], a[2]), gb(b[0], b[1], b[2]);
    CHECK((r.transpose() * ga - r.transpose() * gb).norm() <= 1e-9);
  }
  // path.gltf is written back in glTF's y-up frame: the path's first point there is the file
  // frame's R^T * start.
  const json pg = read_json(dir.path() / "y/path.gltf");
  const json& acc = pg["accessors"][0];
  const auto& s = py["start"];
  const Vec3 start_file = r.transpose() * Vec3(s[0], s[1], s[2]);
  CHECK(acc["min"][1].get<double>() <= start_file.y() + 1e-4);
  CHECK(acc["max"][1].get<double>() >= start_file.y() - 1e-4);
}

TEST_CASE("an independent check: to_plan_frame applied to the file agrees with the coverage",
          "[up][audit]") {
  test::TempDir dir;
  const auto y_up = dir.write("house.gltf", gltf_text(house_y_up()));
  const auto out = dir.path() / "p";
  REQUIRE(test::run_cli(plan_args(y_up, out) + " --fov 84,62", true).exit_code == 0);
  const io::StoredPlan stored = io::read_plan(out / "plan.json");
  const json& input = stored.json["input"];
  // The file as it is (no turn, its scale), turned here by the recorded matrix.
  io::LoadOptions as_is;
  as_is.scale = input["scale"].get<double>();
  as_is.up = UpAxis{2, 1};
  io::LoadedMesh file = io::load_mesh(y_up, as_is);
  const Mat3 r = matrix_of(input["to_plan_frame"]);
  RawMesh raw;
  raw.vertices = file.mesh.vertices;
  for (auto& v : raw.vertices) v = r * v;
  for (std::size_t t = 0; t < file.mesh.triangle_count(); ++t)
    raw.triangles.push_back(file.mesh.triangles[t]);
  const Mesh mine = build_mesh(std::move(raw));
  CHECK(same_box(mine.bbox,
                 Aabb{{stored.json["workspace"]["min"][0].get<double>() + 1.5,
                       stored.json["workspace"]["min"][1].get<double>() + 1.5,
                       stored.json["workspace"]["min"][2].get<double>() + 1.5},
                      {stored.json["workspace"]["max"][0].get<double>() - 1.5,
                       stored.json["workspace"]["max"][1].get<double>() - 1.5,
                       stored.json["workspace"]["max"][2].get<double>() - 1.5}},
                 1e-6));
  // Free space and audit on the test's own mesh, with the plan's workspace and clearance.
  const double clearance = stored.json["constraints"]["clearance"].get<double>();
  Aabb ws;
  ws.add(Vec3(stored.json["workspace"]["min"][0], stored.json["workspace"]["min"][1],
              stored.json["workspace"]["min"][2]));
  ws.add(Vec3(stored.json["workspace"]["max"][0], stored.json["workspace"]["max"][1],
              stored.json["workspace"]["max"][2]));
  const RayCaster caster(mine);
  ReachableOptions ro;
  ro.fallback_voxel_size = clearance;
  const ReachableSpace reachable(mine, ws, clearance, ro);
  const FreeSpace space(caster, mine, ws, clearance, &reachable);
  AuditOptions ao;
  ao.samples = 20000;
  ao.seed = 7;
  ao.sensor = stored.sensor;
  ao.fov_h_deg = 84;
  ao.fov_v_deg = 62;
  ao.coverability_draws = 0;
  const auto views = io::plan_viewpoints(stored);
  const AuditResult a = audit_coverage(mine, caster, space, views, ao);
  // The plan's own audit measures the same thing (area-weighted surface samples, plain rays);
  // its patch-based coverage.fraction counts whole patches and differs by the patch size's
  // discretisation (here about 0.03), so it is compared more loosely.
  const double planned = stored.json["audit"]["coverage"].get<double>();
  const double planned_se = stored.json["audit"]["standard_error"].get<double>();
  const double fraction = stored.json["coverage"]["fraction"].get<double>();
  INFO("audit " << a.coverage << " +- " << a.standard_error << ", plan's audit " << planned
                << " +- " << planned_se << ", plan's fraction " << fraction);
  CHECK(std::abs(a.coverage - planned) <= 4.0 * std::hypot(a.standard_error, planned_se));
  CHECK(std::abs(a.coverage - fraction) <= 0.05);
  // `sightline audit plan.json` reloads the file into the same frame (it checks the triangle
  // count) and agrees too.
  const auto cli = test::run_cli(
      "audit " + test::shell_quote((out / "plan.json").string()) + " --json --points 20000", false);
  REQUIRE(cli.exit_code == 0);
  const json j = json::parse(cli.output);
  CHECK(std::abs(j["coverage"].get<double>() - a.coverage) <=
        4.0 * std::hypot(j["standard_error"].get<double>(), a.standard_error));
  // Read as z-up, the same guards see a different surface (the check can fail).
  const auto wrong = test::run_cli(
      "audit " + test::shell_quote(y_up.string()) + " --up +z --fov 84,62 --viewpoints " +
          test::shell_quote((out / "plan.json").string()) + " --json --max-range 5",
      false);
  REQUIRE(wrong.exit_code == 0);
  CHECK(json::parse(wrong.output)["coverage"].get<double>() < a.coverage - 0.1);
}

TEST_CASE("export refuses a mission below the origin unless told, --min-altitude fixes it",
          "[up][missions]") {
  test::TempDir dir;
  // A 2 m cube from z = 0: its bottom face is seen from below the ground.
  const auto mesh = dir.write("cube.obj", obj_text({box({0, 0, 0}, {2, 2, 2})}));
  const std::string origin = " --origin=49.1,8.4,120";
  const auto out = dir.path() / "low";
  REQUIRE(test::run_cli(plan_args(mesh, out), true).exit_code == 0);
  const std::string exp = "export " + test::shell_quote((out / "plan.json").string()) + " -o " +
                          test::shell_quote((out / "m").string()) + " --format csv,qgc" + origin;
  const auto refused = test::run_cli(exp, true);
  INFO(refused.output);
  CHECK(refused.exit_code == 1);
  CHECK(refused.output.find("below the origin's altitude") != std::string::npos);
  CHECK(refused.output.find("the lowest, waypoint") != std::string::npos);
  CHECK(refused.output.find("--min-altitude") != std::string::npos);
  CHECK(refused.output.find("--up") != std::string::npos);
  CHECK(!fs::exists(out / "m/mission.csv"));
  CHECK(!fs::exists(out / "m/mission.plan"));
  const auto allowed = test::run_cli(exp + " --allow-below-origin", true);
  CHECK(allowed.exit_code == 0);
  CHECK(fs::exists(out / "m/mission.csv"));

  // Planned with a floor, plan --export writes the mission; every waypoint is >= 0.5 m up.
  const auto high = dir.path() / "high";
  const auto r = test::run_cli(
      plan_args(mesh, high) + " --min-altitude 0.5 --export csv,qgc,kml,wpl" + origin, true);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto rows = read_csv(high / "mission.csv");
  REQUIRE(!rows.empty());
  for (const auto& row : rows) {
    REQUIRE(row.count("alt_m"));
    CHECK(std::stod(row.at("alt_m")) >= 0.5);
  }
  CHECK(read_json(high / "plan.json")["constraints"]["min_altitude"] == 0.5);
}
