// The camera through the CLI: bad camera flags are refused naming the flag, `sightline
// visibility` with a camera sees less than without, and a plan with --camera writes its GSD range.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/math.hpp"
#include "tests/cli_run.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;

namespace {

const std::filesystem::path kSource = SIGHTLINE_SOURCE_DIR;

}  // namespace

TEST_CASE("bad camera flags are refused with the flag's name", "[camera][cli]") {
  const auto err = [](const std::string& args) {
    return test::run_cli("plan " + (kSource / "scenes/two_cubes.obj").string() +
                             " -o /dev/null --no-render " + args,
                         true)
        .output;
  };
  CHECK(err("--gsd 1").find("--gsd") != std::string::npos);
  CHECK(err("--fov 60,40 --gsd 1").find("--gsd") != std::string::npos);
  CHECK(err("--pitch-range=-60,0").find("--pitch-range") != std::string::npos);
  CHECK(err("--fov 60").find("--fov") != std::string::npos);
  CHECK(err("--fov 60,40 --yaw sideways").find("--yaw") != std::string::npos);
  CHECK(err("--fov 60,40 --guards greedy").find("--guards") != std::string::npos);
}

TEST_CASE(
    "sightline visibility with a camera sees less than without, and a plan with --camera "
    "writes its GSD range",
    "[camera][cli]") {
  const std::string mesh = (kSource / "scenes/two_cubes.obj").string();
  const auto seen = [&](const std::string& args) {
    const auto r = test::run_cli("visibility " + mesh + " --from 0.5,0.5,3 --json " + args, false);
    REQUIRE(r.exit_code == 0);
    return nlohmann::json::parse(r.output)["seen_area"].get<double>();
  };
  const double all = seen("");
  const double down = seen("--fov 60,40 --look-at 0.5,0.5,0");
  const double up = seen("--fov 60,40 --yaw 0 --pitch 90");
  CHECK(down > 0.0);
  CHECK(down < all);
  CHECK(up == 0.0);
  const test::TempDir dir;
  const auto r =
      test::run_cli("plan " + mesh + " --config " + (kSource / "scenes/two_cubes.toml").string() +
                        " -o " + (dir.path() / "p").string() + " --no-render --camera " +
                        (kSource / "scenes/camera_phantom4pro.toml").string() + " --gsd 0.5",
                    false);
  REQUIRE(r.exit_code == 0);
  std::ifstream in(dir.path() / "p/plan.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["constraints"]["gsd_mm_per_px"] == 0.5);
  CHECK(j["constraints"]["max_range"].get<double>() == Approx(0.5 * 3.648));
  CHECK(j["constraints"]["fov_h_deg"].get<double>() == Approx(rad_to_deg(2 * std::atan(0.75))));
}
