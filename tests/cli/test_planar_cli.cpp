// `sightline plan` on floor plans (GeoJSON, WKT): the planar branch of the plan job, through
// the real executable.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "io/planar_file.hpp"
#include "tests/cli_run.hpp"
#include "tests/file_text.hpp"
#include "tests/temp_dir.hpp"

using sightline::test::run_cli;
using sightline::test::shell_quote;
using sightline::test::TempDir;
using json = nlohmann::json;

namespace {

std::string scene(const std::string& name) {
  return std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/" + name;
}

json read_plan(const std::filesystem::path& dir) {
  return json::parse(sightline::test::read_text(dir / "plan.json"));
}

// Runs `plan FILE -o OUT ARGS`, requires success and returns plan.json.
json plan_floor(const std::string& file, const std::filesystem::path& out,
                const std::string& args) {
  const auto r = run_cli("plan " + shell_quote(file) + " -o " + shell_quote(out.string()) + " " + args,
                         true, 120);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  return read_plan(out);
}

// Everything plan.json says about points, at z = 0.
void check_flat(const json& j) {
  for (const auto& g : j["guards"]) CHECK(g["position"][2].get<double>() == 0.0);
  for (const auto& g : j["unreachable_guards"]) CHECK(g["position"][2].get<double>() == 0.0);
  for (const auto& p : j["path"]) CHECK(p[2].get<double>() == 0.0);
  CHECK(j["start"][2].get<double>() == 0.0);
  CHECK(j["workspace"]["min"][2].get<double>() == 0.0);
  CHECK(j["workspace"]["max"][2].get<double>() == 0.0);
}

double path_sum(const json& j) {
  double s = 0;
  const auto& p = j["path"];
  for (std::size_t i = 1; i < p.size(); ++i) {
    s += std::hypot(p[i][0].get<double>() - p[i - 1][0].get<double>(),
                    p[i][1].get<double>() - p[i - 1][1].get<double>());
  }
  return s;
}

bool on_path(const json& j, const json& pos) {
  for (const auto& p : j["path"]) {
    if (std::abs(p[0].get<double>() - pos[0].get<double>()) < 1e-12 &&
        std::abs(p[1].get<double>() - pos[1].get<double>()) < 1e-12)
      return true;
  }
  return false;
}

// plan.json without the wall-clock fields.
json without_times(json j) {
  j.erase("timings_ms");
  if (j.contains("roadmap")) j["roadmap"].erase("build_ms");
  return j;
}

const char* kSquareRoom =
    R"({"type": "Polygon", "coordinates": [[[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]]]})";
const char* kSquareWithHole =
    R"({"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [
        [[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]],
        [[4, 4], [6, 4], [6, 6], [4, 6], [4, 4]]]}})";

}  // namespace

TEST_CASE("plan on hilbert2 at 60 degrees: a 3D-schema plan.json at z = 0", "[cli][planar]") {
  TempDir dir;
  const auto out = dir.path() / "h2";
  const json j = plan_floor(scene("hilbert2.geojson"), out, "--max-incidence 60");
  CHECK(j["schema"] == "sightline.plan/1");
  CHECK(j["planar"] == true);
  CHECK(j["mode"] == "interior");
  CHECK(j["input"]["edges"] == 66);
  CHECK(j["input"]["triangles"] == 0);
  CHECK(j["input"]["surface_area"].get<double>() == Approx(66.0));
  CHECK(j["patches"]["count"].get<std::size_t>() >= 66);
  check_flat(j);
  const std::size_t n = j["guards"].size();
  REQUIRE(n > 1);
  CHECK(j["unreachable_guards"].empty());
  CHECK(j["coverage"]["fraction_of_reachable"].get<double>() >= 0.99 - 1e-12);
  CHECK(j["status"] == "complete");
  // The tour visits every guard once, and the path passes through each of them.
  std::vector<int> visits(n, 0);
  for (const auto& id : j["tour"]) ++visits.at(id.get<std::size_t>());
  CHECK(std::all_of(visits.begin(), visits.end(), [](int v) { return v == 1; }));
  for (const auto& g : j["guards"]) CHECK(on_path(j, g["position"]));
  CHECK(j["path_length"].get<double>() == Approx(path_sum(j)).epsilon(1e-12));
  CHECK(j["tour_stats"]["lower_bound"].get<double>() <=
        j["tour_stats"]["improved_length"].get<double>() + 1e-9);
  CHECK(j["path_length"].get<double>() ==
        Approx(j["tour_stats"]["improved_length"].get<double>()).epsilon(1e-9));

  // Every path segment stays in the floor plan (exact test of the planar kernel).
  const auto sc = sightline::io::load_planar_scene(scene("hilbert2.geojson"),
                                                   sightline::io::PlanarMode::Interior);
  const auto& p = j["path"];
  for (std::size_t i = 1; i < p.size(); ++i) {
    const sightline::Vec2 a(p[i - 1][0].get<double>(), p[i - 1][1].get<double>());
    const sightline::Vec2 b(p[i][0].get<double>(), p[i][1].get<double>());
    CHECK(sc.segment_free(a, b));
  }

  // The same companion files as a 3D plan, and the pictures.
  for (const char* f : {"guards.csv", "path.csv", "path.ply", "path.gltf", "config.toml",
                        "view_top.png", "view_iso.png"}) {
    CHECK(std::filesystem::exists(out / f));
  }
  CHECK(sightline::test::read_text(out / "view_top.png").substr(1, 3) == "PNG");
  CHECK(sightline::test::read_text(out / "view_top.png") ==
        sightline::test::read_text(out / "view_iso.png"));
  const std::string csv = sightline::test::read_text(out / "guards.csv");
  CHECK(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) == n + 1);

  // The effective configuration reproduces the plan. Only the roadmap differs: the start,
  // now given, is a terminal of its own instead of being the first guard's.
  const auto again = dir.path() / "again";
  json k = plan_floor(scene("hilbert2.geojson"), again,
                      "--no-render --config " + shell_quote((out / "config.toml").string()));
  json j2 = j;
  k.erase("roadmap");
  j2.erase("roadmap");
  CHECK(without_times(k) == without_times(j2));
}

TEST_CASE("plan on a convex room with no incidence limit needs exactly one guard",
          "[cli][planar]") {
  TempDir dir;
  const auto file = dir.write("room.geojson", kSquareRoom);
  const json j = plan_floor(file.string(), dir.path() / "out", "--max-incidence 90 --no-render");
  CHECK(j["guards"].size() == 1);
  CHECK(j["coverage"]["fraction"].get<double>() == Approx(1.0));
  CHECK(j["path_length"].get<double>() == 0.0);
  CHECK(!std::filesystem::exists(dir.path() / "out" / "view_top.png"));
}

TEST_CASE("plan reads WKT floor plans, and a start outside them is a --start error",
          "[cli][planar]") {
  TempDir dir;
  const auto file = dir.write("l.wkt", "POLYGON ((0 0, 10 0, 10 10, 8 10, 8 2, 0 2, 0 0))");
  const json j =
      plan_floor(file.string(), dir.path() / "out", "--no-render --closed --start 1,1,5");
  CHECK(j["planar"] == true);
  CHECK(j["input"]["edges"] == 6);
  CHECK(!j["guards"].empty());
  CHECK(j["closed"] == true);
  CHECK(j["start"] == json::array({1.0, 1.0, 0.0}));
  CHECK(j["path"].front() == j["path"].back());
  CHECK(j["coverage"]["fraction_of_reachable"].get<double>() >= 0.99 - 1e-12);

  const auto bad = run_cli("plan " + shell_quote(file.string()) + " -o " +
                               shell_quote((dir.path() / "bad").string()) + " --start 5,5,0",
                           true);
  CHECK(bad.exit_code == 2);
  CHECK(bad.output.find("--start") != std::string::npos);
  const auto greedy = run_cli("plan " + shell_quote(file.string()) + " -o " +
                                  shell_quote((dir.path() / "bad").string()) + " --guards greedy",
                              true);
  CHECK(greedy.exit_code == 2);
  CHECK(greedy.output.find("--guards") != std::string::npos);
}

TEST_CASE("exterior plan of a square with a courtyard: no reachable guard inside the shape",
          "[cli][planar]") {
  TempDir dir;
  const auto file = dir.write("block.geojson", kSquareWithHole);
  const json j = plan_floor(file.string(), dir.path() / "out", "--exterior --no-render");
  CHECK(j["mode"] == "exterior");
  CHECK(j["input"]["edges"] == 12);  // the enclosing rectangle's 4 included
  CHECK(j["input"]["surface_area"].get<double>() == Approx(48.0));
  check_flat(j);
  REQUIRE(!j["guards"].empty());
  for (const auto& g : j["guards"]) {
    const double x = g["position"][0], y = g["position"][1];
    CHECK((x < 0 || x > 10 || y < 0 || y > 10));
  }
  // The courtyard is free but cut off from the outside: its guards cannot be reached, so they
  // are reported apart and its walls count as unreachable.
  for (const auto& g : j["unreachable_guards"]) {
    const double x = g["position"][0], y = g["position"][1];
    CHECK((x > 4 && x < 6 && y > 4 && y < 6));
  }
  if (!j["unreachable_guards"].empty()) {
    CHECK(j["coverage"]["unreachable_area"].get<double>() == Approx(8.0));
  }
  CHECK(j["coverage"]["fraction_of_reachable"].get<double>() >= 0.99 - 1e-12);
  for (const auto& g : j["guards"]) CHECK(on_path(j, g["position"]));
}

TEST_CASE("a malformed floor plan fails with exit 1 naming the file", "[cli][planar]") {
  TempDir dir;
  const auto file = dir.write("broken.geojson", R"({"type": "Polygon", "coordinates": [[[0, 0], [1, 0])");
  const auto r = run_cli("plan " + shell_quote(file.string()) + " -o " +
                             shell_quote((dir.path() / "out").string()),
                         true);
  CHECK(r.exit_code == 1);
  CHECK(r.output.find("broken.geojson") != std::string::npos);
  CHECK(!std::filesystem::exists(dir.path() / "out" / "plan.json"));
  // --exterior means nothing for a mesh.
  const auto mesh = run_cli("plan " + shell_quote(scene("two_cubes.obj")) + " -o " +
                                shell_quote((dir.path() / "m").string()) + " --exterior",
                            true);
  CHECK(mesh.exit_code == 2);
  CHECK(mesh.output.find("--exterior") != std::string::npos);
}

TEST_CASE("planar plans are the same on 1 and 2 threads", "[cli][planar][determinism]") {
  TempDir dir;
  for (const char* name : {"hilbert2.geojson", "office.geojson"}) {
    const json one = plan_floor(scene(name), dir.path() / "t1", "--no-render --threads 1 --seed 7");
    const json two = plan_floor(scene(name), dir.path() / "t2", "--no-render --threads 2 --seed 7");
    CHECK(without_times(one) == without_times(two));
    CHECK(sightline::test::read_text(dir.path() / "t1" / "path.csv") ==
          sightline::test::read_text(dir.path() / "t2" / "path.csv"));
  }
}

TEST_CASE("plan on a floor plan with --fov: headings in plan.json, CSV and config", "[cli][planar][sector]") {
  TempDir dir;
  const auto out = dir.path() / "fov";
  const json j = plan_floor(scene("hilbert2.geojson"), out, "--no-render --fov 90");
  CHECK(j["constraints"]["fov_h_deg"] == 90.0);
  CHECK(j["constraints"]["heading"] == "free");
  CHECK(j["coverage"]["fraction_of_reachable"].get<double>() >= 0.99 - 1e-12);
  const std::size_t n = j["guards"].size();
  REQUIRE(n > 0);
  for (const auto& g : j["guards"]) {
    const double h = g["heading_deg"].get<double>();
    CHECK(h > -180.0);
    CHECK(h <= 180.0);
  }
  // The CSV files carry the heading last, guard rows only in path.csv.
  const std::string guards = sightline::test::read_text(out / "guards.csv");
  CHECK(guards.rfind("id,x,y,z,new_area,seen_area,heading_deg\n", 0) == 0);
  std::istringstream rows(guards);
  std::string row;
  std::getline(rows, row);
  for (std::size_t g = 0; g < n && std::getline(rows, row); ++g) {
    const double h = std::stod(row.substr(row.rfind(',') + 1));
    CHECK(h == Approx(j["guards"][g]["heading_deg"].get<double>()).margin(1e-6));
  }
  CHECK(sightline::test::read_text(out / "path.csv")
            .rfind("x,y,z,is_guard,guard_id,heading_deg\n", 0) == 0);
  // The effective configuration repeats it (the start, now given, changes only the roadmap).
  json again = plan_floor(scene("hilbert2.geojson"), dir.path() / "again",
                          "--no-render --config " + shell_quote((out / "config.toml").string()));
  json first = j;
  again.erase("roadmap");
  first.erase("roadmap");
  CHECK(without_times(again) == without_times(first));

  // A fixed heading is every guard's.
  const json fixed = plan_floor(scene("hilbert2.geojson"), dir.path() / "fixed",
                                "--no-render --fov 120 --yaw fixed:30 --coverage 0.5");
  CHECK(fixed["constraints"]["heading"] == 30.0);
  for (const auto& g : fixed["guards"]) CHECK(g["heading_deg"] == 30.0);

  // Without --fov nothing of it is written.
  const json omni = plan_floor(scene("hilbert2.geojson"), dir.path() / "omni", "--no-render");
  CHECK_FALSE(omni["constraints"].contains("fov_h_deg"));
  CHECK_FALSE(omni["guards"][0].contains("heading_deg"));
  CHECK(sightline::test::read_text(dir.path() / "omni" / "guards.csv").find("heading") ==
        std::string::npos);
}

TEST_CASE("floor-plan sector flags: errors name the flag", "[cli][planar][sector]") {
  TempDir dir;
  const std::string base = "plan " + shell_quote(scene("hilbert2.geojson")) + " -o " +
                           shell_quote((dir.path() / "x").string()) + " --no-render ";
  for (const auto& [args, flag] : std::vector<std::pair<std::string, std::string>>{
           {"--fov 0", "--fov"},
           {"--fov 360.5", "--fov"},
           {"--fov 90,60", "--fov"},
           {"--camera " + shell_quote(scene("camera_phantom4pro.toml")), "--camera"},
           {"--fov 90 --pitch-range -10,10", "--pitch-range"},
           {"--yaw fixed:10", "--yaw"}}) {
    const auto r = run_cli(base + args, true, 60);
    INFO(args << ": " << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(flag) != std::string::npos);
  }
  CHECK(run_cli(base + "--fov 360 --coverage 0.5", true, 60).exit_code == 0);
}
