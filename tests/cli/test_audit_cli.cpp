// sightline audit through the CLI: a plan's audit with its mesh gone, on a real open mesh within
// the audit's own stated error, and on a model wound inwards (audited turned round, as planned).
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "tests/cli_run.hpp"
#include "tests/scenes.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

RawMesh inward(RawMesh raw) {
  for (auto& t : raw.triangles) std::swap(t[1], t[2]);
  return raw;
}

}  // namespace

TEST_CASE("audit CLI: a plan whose mesh is gone names the path", "[audit][cli]") {
  test::TempDir dir;
  fs::copy_file(fs::path(SIGHTLINE_SOURCE_DIR) / "scenes/two_cubes.obj", dir.path() / "m.obj");
  const std::string d = test::shell_quote(dir.path().string());
  const auto plan =
      test::run_cli("plan " + d + "/m.obj --max-range 3 --no-render -o " + d + "/p", true);
  REQUIRE(plan.exit_code == 0);
  const auto ok = test::run_cli("audit " + d + "/p/plan.json --points 2000 --json", false);
  REQUIRE(ok.exit_code == 0);
  CHECK_THAT(ok.output, Contains("\"coverage\""));
  CHECK_THAT(ok.output, Contains("\"gaps\""));
  fs::remove(dir.path() / "m.obj");
  const auto gone = test::run_cli("audit " + d + "/p/plan.json", true);
  CHECK(gone.exit_code == 1);
  CHECK_THAT(gone.output, Contains("m.obj"));
}

TEST_CASE("audit CLI: on a real open mesh agrees with the plan within its stated error",
          "[audit][cli]") {
  // Wuson.ply (assimp-testmodels, 3.7k triangles, 412 open edges once welded): the planner
  // judges patches by their centres, the audit its own area-uniform samples, so the two may
  // differ by the audit's sampling error and a little more; three of its standard errors is
  // the allowance (1 SE, at 20k samples about 0.0015, would fail one seed in three by chance).
  const fs::path mesh = "/usr/share/assimp/models/PLY/Wuson.ply";
  if (!fs::exists(mesh)) return;  // assimp-testmodels missing
  test::TempDir dir;
  const std::string d = test::shell_quote(dir.path().string());
  const auto plan =
      test::run_cli("plan " + test::shell_quote(mesh.string()) +
                        " --no-render --no-guard-bound --audit-points 0 -o " + d + "/p",
                    true);
  REQUIRE(plan.exit_code == 0);
  nlohmann::json planned;
  std::ifstream(dir.path() / "p/plan.json") >> planned;
  const auto audit = test::run_cli("audit " + d + "/p/plan.json --points 20000 --json", false);
  REQUIRE(audit.exit_code == 0);
  const auto a = nlohmann::json::parse(audit.output);
  const double se = a.at("standard_error").get<double>();
  const double fraction = planned.at("coverage").at("fraction").get<double>();
  INFO("planned " << fraction << ", audited " << a.at("coverage").get<double>() << " +- " << se);
  CHECK(a.at("samples").get<int>() == 20000);
  CHECK(a.at("viewpoints").get<std::size_t>() == planned.at("guards").size());
  CHECK(a.at("viewpoints_inside_solid").get<int>() == 0);
  // The binomial error of the stated fraction, as the audit states it.
  const double p = a.at("coverage").get<double>();
  CHECK(se == Approx(std::sqrt(p * (1 - p) / 20000)).epsilon(0.05));
  CHECK(std::abs(p - fraction) <= 3 * se);
}

TEST_CASE("audit CLI: a plan of an inward-wound model is audited turned round, as planned",
          "[facing][audit][cli]") {
  // An open cube (0.05 m hole) wound inwards, as an OBJ file: build_mesh keeps its winding.
  test::TempDir dir;
  const RawMesh raw = inward(test::box_with_hole_raw(Vec3::Zero(), Vec3::Ones(), 0.05));
  {
    std::ofstream obj(dir.path() / "in.obj");
    for (const auto& v : raw.vertices) obj << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const auto& t : raw.triangles)
      obj << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  }
  const std::string d = test::shell_quote(dir.path().string());
  const auto plan = test::run_cli(
      "plan " + d +
          "/in.obj --max-range 3 --patch-size 0.25 --no-guard-bound --audit-points 4000 "
          "--no-render --quiet -o " +
          d + "/p",
      true);
  REQUIRE(plan.exit_code == 0);
  const auto warned = test::run_cli("audit " + d + "/p/plan.json --points 4000", true);
  REQUIRE(warned.exit_code == 0);
  CHECK_THAT(warned.output, Catch::Matchers::Contains("flipped"));
  const auto audit = test::run_cli("audit " + d + "/p/plan.json --points 4000 --json", false);
  REQUIRE(audit.exit_code == 0);
  // The plan's own audit (on the turned mesh) and the CLI's agree; on the file's winding the CLI
  // would see next to nothing (the inside faces a robot outside never sees).
  std::ifstream in(dir.path() / "p" / "plan.json");
  const double own = nlohmann::json::parse(in).at("audit").at("coverage").get<double>();
  REQUIRE(own > 0.8);
  const double cli = nlohmann::json::parse(audit.output).at("coverage").get<double>();
  CHECK(std::abs(cli - own) <= 0.03);
}
