// Bad numbers through the CLI: every invalid value is refused with exit 2 and a message naming
// its flag; the edge values that have a meaning (unlimited range, 90 degrees, coverage 1, a
// workspace with no free space) are answered. The answers are read back from plan.json.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/cli_run.hpp"
#include "tests/file_text.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;

namespace {

// A quick plan of the two-cube scene with `flags` appended; stderr captured.
test::CliResult plan(const test::TempDir& dir, const std::string& flags) {
  return test::run_cli("plan " + test::shell_quote(test::kTwoCubesObj) + " -o " +
                           test::shell_quote((dir.path() / "out").string()) +
                           " --no-render --max-range 3 --max-incidence 60 --patch-size 0.25 "
                           "--time-limit 20 " +
                           flags,
                       true, 120);
}

nlohmann::json plan_json(const test::TempDir& dir) {
  std::ifstream in(dir.path() / "out" / "plan.json");
  return nlohmann::json::parse(in);
}

struct Bad {
  std::string flags;
  std::string named;  // the flag the message must contain
};

}  // namespace

TEST_CASE("bad numbers are refused with exit 2 naming the flag", "[cli][bad-numbers]") {
  const std::vector<Bad> cases = {
      {"--max-range nan", "--max-range"},       {"--max-range -1", "--max-range"},
      {"--max-range 0", "--max-range"},         {"--min-range inf", "--min-range"},
      {"--min-range -0.5", "--min-range"},      {"--min-range nan", "--min-range"},
      {"--min-range 4", "--min-range"},  // not below --max-range 3
      {"--max-incidence 0", "--max-incidence"}, {"--max-incidence -10", "--max-incidence"},
      {"--max-incidence 90.5", "--max-incidence"}, {"--max-incidence nan", "--max-incidence"},
      {"--max-incidence inf", "--max-incidence"}, {"--patch-size 0", "--patch-size"},
      {"--patch-size -1", "--patch-size"},      {"--patch-size nan", "--patch-size"},
      {"--patch-size inf", "--patch-size"},     {"--coverage 0", "--coverage"},
      {"--coverage 1.5", "--coverage"},         {"--coverage -0.2", "--coverage"},
      {"--coverage nan", "--coverage"},         {"--coverage inf", "--coverage"},
      {"--clearance nan", "--clearance"},       {"--clearance -1", "--clearance"},
      {"--clearance inf", "--clearance"},       {"--margin nan", "--margin"},
      {"--margin inf", "--margin"},             {"--time-limit nan", "--time-limit"},
      {"--time-limit 0", "--time-limit"},       {"--time-limit -3", "--time-limit"},
      {"--max-guards 0", "--max-guards"},       {"--candidates 0", "--candidates"},
      {"--scale 0", "--scale"},                 {"--scale nan", "--scale"},
      {"--scale -2", "--scale"},                {"--scale inf", "--scale"},
      {"--workspace 1,1,1,0,0,0", "--workspace"}, {"--workspace nan,0,0,1,1,1", "--workspace"},
      {"--workspace 0,0,0,inf,1,1", "--workspace"}, {"--start nan,0,0", "--start"},
      {"--start 0,inf,0", "--start"},
      // On cube_a's top face (the unit cube at the origin): blocked for any clearance.
      {"--start 0.5,0.5,1", "--start"},
      // Outside the workspace (bounding box grown by the default margin).
      {"--start 100,0,0", "--start"},
  };
  test::TempDir dir;
  for (const auto& c : cases) {
    INFO(c.flags);
    const auto r = plan(dir, c.flags);
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(c.named) != std::string::npos);
    // Refused before anything is written.
    CHECK_FALSE(std::filesystem::exists(dir.path() / "out" / "plan.json"));
  }
}

TEST_CASE("edge values with a meaning are answered", "[cli][bad-numbers]") {
  const std::vector<std::string> ok = {
      "--max-range inf",      // unlimited range, the default spelled out
      "--max-incidence 90",   // any angle in front of the surface
      "--coverage 1",         // everything reachable
      "--min-range 0",
      "--clearance 0",
  };
  for (const auto& flags : ok) {
    INFO(flags);
    test::TempDir dir;
    const auto r = plan(dir, flags);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const auto j = plan_json(dir);
    CHECK(j["coverage"]["fraction_of_reachable"].get<double>() >=
          j["coverage"]["target"].get<double>() * (1 - 1e-9));
  }
}

TEST_CASE("a workspace with no free space is answered: no_free_space, all unreachable",
          "[cli][bad-numbers]") {
  // Entirely inside cube_a: every candidate viewpoint is in the solid.
  test::TempDir dir;
  const auto r = plan(dir, "--workspace 0.2,0.2,0.2,0.8,0.8,0.8");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto j = plan_json(dir);
  CHECK(j["status"] == "no_free_space");
  CHECK_THAT(r.output, Catch::Contains("no free space: the robot can reach no position"));
  CHECK(j["guards"].empty());
  CHECK(j["coverage"]["covered_area"].get<double>() == 0.0);
  CHECK(j["coverage"]["unreachable_area"].get<double>() ==
        Approx(j["coverage"]["total_area"].get<double>()));
  CHECK(j["path"].empty());
}
