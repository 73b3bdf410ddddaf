// Photogrammetry coverage through the CLI (issue 26): --views-per-point and
// --triangulation-angle reach plan.json and config.toml; a single-view plan keeps its keys;
// `sightline audit` counts the plan's rule on its own samples and agrees with the claim.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/cli_run.hpp"
#include "tests/file_text.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

}  // namespace

TEST_CASE("views CLI: K = 3 plans record the rule, histogram and an audit that agrees",
          "[views][cli]") {
  test::TempDir dir;
  const std::string d = test::shell_quote(dir.path().string());
  const std::string scene =
      test::shell_quote((fs::path(SIGHTLINE_SOURCE_DIR) / "scenes/two_cubes.obj").string());
  const std::string config =
      test::shell_quote((fs::path(SIGHTLINE_SOURCE_DIR) / "scenes/two_cubes.toml").string());
  const auto one =
      test::run_cli("plan " + scene + " --config " + config +
                        " --no-render --no-guard-bound --audit-points 0 -o " + d + "/one",
                    true);
  REQUIRE(one.exit_code == 0);
  const auto single = test::read_json(dir.path() / "one/plan.json");
  CHECK_FALSE(single["constraints"].contains("views_per_point"));
  CHECK_FALSE(single["coverage"].contains("views_histogram"));

  const auto three = test::run_cli(
      "plan " + scene + " --config " + config +
          " --views-per-point 3 --triangulation-angle 10,40 --no-render --no-guard-bound -o " + d +
          "/three",
      true);
  REQUIRE(three.exit_code == 0);
  const auto j = test::read_json(dir.path() / "three/plan.json");
  CHECK(j["constraints"]["views_per_point"] == 3);
  CHECK(j["constraints"]["triangulation_angle_deg"][0] == 10.0);
  CHECK(j["constraints"]["triangulation_angle_deg"][1] == 40.0);
  const auto& c = j["coverage"];
  REQUIRE(c["views_histogram"].size() == 11);
  double sum = 0.0, at_least_3 = 0.0;
  for (std::size_t b = 0; b < 11; ++b) {
    sum += c["views_histogram"][b].get<double>();
    if (b >= 3) at_least_3 += c["views_histogram"][b].get<double>();
  }
  CHECK(sum == Approx(1.0));
  // Meeting the rule needs three views: the rule's fraction is at most the area seen 3+ times.
  CHECK(c["fraction"].get<double>() <= at_least_3 + 1e-9);
  CHECK(c["single_view_fraction"].get<double>() >= c["fraction"].get<double>());
  CHECK(c["fraction"].get<double>() >= 0.99 * (1 - 1e-9));
  CHECK(j["guards"].size() > single["guards"].size());
  std::stringstream toml;
  toml << std::ifstream(dir.path() / "three/config.toml").rdbuf();
  CHECK_THAT(toml.str(), Contains("views_per_point = 3"));
  CHECK_THAT(toml.str(), Contains("triangulation_angle = [10"));

  // The audit takes the plan's rule and counts it on its own samples.
  const auto audit = test::run_cli("audit " + d + "/three/plan.json --points 20000 --json", false);
  REQUIRE(audit.exit_code == 0);
  const auto a = nlohmann::json::parse(audit.output.substr(audit.output.find('{')));
  CHECK(a["views_per_point"] == 3);
  CHECK(a["views_coverage"].get<double>() == Approx(c["fraction"].get<double>()).margin(0.01));
  // Asking for fewer views on the same viewpoints can only count more area.
  const auto two = test::run_cli(
      "audit " + d + "/three/plan.json --points 20000 --json --views-per-point 2", false);
  REQUIRE(two.exit_code == 0);
  const auto a2 = nlohmann::json::parse(two.output.substr(two.output.find('{')));
  CHECK(a2["views_coverage"].get<double>() >= a["views_coverage"].get<double>());
}

TEST_CASE("views CLI: bad rule parameters name their flag", "[views][cli]") {
  test::TempDir dir;
  const std::string d = test::shell_quote(dir.path().string());
  const std::string scene =
      test::shell_quote((fs::path(SIGHTLINE_SOURCE_DIR) / "scenes/two_cubes.obj").string());
  const auto bad = test::run_cli("plan " + scene +
                                     " --views-per-point 2 --triangulation-angle "
                                     "50,40 --no-render -o " +
                                     d + "/p",
                                 true);
  CHECK(bad.exit_code != 0);
  CHECK_THAT(bad.output, Contains("--triangulation-angle"));
  const auto greedy = test::run_cli(
      "plan " + scene + " --views-per-point 2 --guards greedy --no-render -o " + d + "/q", true);
  CHECK(greedy.exit_code != 0);
  CHECK_THAT(greedy.output, Contains("--views-per-point"));
}
