// Determinism through the CLI: the same mesh, config and seed give a byte-identical plan.json
// on 1 and 2 threads and across runs. Only wall-clock fields differ between runs; they are
// removed (timings_ms, roadmap.build_ms) before comparing the serialised text.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/cli_run.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;

namespace {

const std::string kScene = std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/cubes_and_tetrahedra";

// Plans the scene with its TOML into dir/NAME and returns plan.json without timings, as text.
std::string plan_without_timings(const test::TempDir& dir, const std::string& name,
                                 int threads) {
  const auto out = dir.path() / name;
  const auto r = test::run_cli("plan " + test::shell_quote(kScene + ".obj") + " --config " +
                                   test::shell_quote(kScene + ".toml") + " -o " +
                                   test::shell_quote(out.string()) +
                                   // The guard bound is included: its budget is counted
                                   // work, not time, so it must be identical too.
                                   " --no-render --seed 7 --threads " + std::to_string(threads),
                               true, 280);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  std::ifstream in(out / "plan.json");
  auto j = nlohmann::ordered_json::parse(in);
  j.erase("timings_ms");
  j["roadmap"].erase("build_ms");
  return j.dump(1);
}

}  // namespace

TEST_CASE("plan.json is byte-identical across thread counts and runs", "[cli][determinism]") {
  test::TempDir dir;
  const std::string one = plan_without_timings(dir, "t1", 1);
  const std::string two = plan_without_timings(dir, "t2", 2);
  const std::string again = plan_without_timings(dir, "t2-again", 2);
  CHECK(one == two);
  CHECK(two == again);
  // The comparison means something only if the plan is non-trivial.
  const auto j = nlohmann::json::parse(one);
  CHECK(j["guards"].size() >= 2);
  CHECK(j["path"].size() >= 2);
  CHECK(j["guard_bound"]["lower"].get<int>() >= 1);
  CHECK(j["guard_bound"]["fractional_witness"]["work"].get<double>() > 0);
}
