// `sightline info`: output keys, units, and exit codes (0 ok, 1 input failure, 2 usage).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "tests/cli_run.hpp"

using sightline::test::run_cli;
using sightline::test::shell_quote;

namespace {
const std::string kTwoCubes = shell_quote(std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/two_cubes.obj");
}

TEST_CASE("info --json reports the mesh statistics", "[cli]") {
  const auto r = run_cli("info --json " + kTwoCubes, false);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.output);
  CHECK(j["triangles"] == 24);
  CHECK(j["vertices"] == 16);
  CHECK(j["objects"] == 2);
  CHECK(j["surface_area"].get<double>() == Approx(12.0));
  CHECK(j["closed"] == true);
  CHECK(j["bbox"]["max"][0].get<double>() == Approx(3.0));
  for (const char* key : {"bbox", "degenerate_dropped", "vertices_welded", "points_lines_dropped",
                          "load_ms", "bvh_ms"}) {
    CHECK(j.contains(key));
  }
}

TEST_CASE("info converts units and prints text by default", "[cli]") {
  const auto j = nlohmann::json::parse(run_cli("info --json --units mm " + kTwoCubes, false).output);
  CHECK(j["surface_area"].get<double>() == Approx(12e-6));
  const auto text = run_cli("info " + kTwoCubes, false);
  CHECK(text.exit_code == 0);
  CHECK(text.output.find("surface_area") != std::string::npos);
}

TEST_CASE("info exit codes: 1 for bad input, 2 for bad usage", "[cli]") {
  const auto missing = run_cli("info no-such-file.obj", true);
  CHECK(missing.exit_code == 1);
  CHECK(missing.output.find("no-such-file.obj") != std::string::npos);
  CHECK(run_cli("info --units yd " + kTwoCubes, true).exit_code == 2);
  CHECK(run_cli("info --scale -1 " + kTwoCubes, true).exit_code == 2);
  CHECK(run_cli("info --scale 2 --units m " + kTwoCubes, true).exit_code == 2);
  CHECK(run_cli("info", true).exit_code == 2);
}
