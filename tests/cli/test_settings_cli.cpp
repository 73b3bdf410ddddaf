// The settings table through the CLI: a number out of its range exits 2 naming the flag and the
// range before any work; a config file's unknown key exits 2 naming the file and the key; the
// config.toml a plan writes replans to the same plan (and to the same config.toml).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/cli_run.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;

namespace {

const std::string kScenes = std::string(SIGHTLINE_SOURCE_DIR) + "/scenes/";

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

test::CliResult plan_quiet(const std::string& input, const std::filesystem::path& out,
                           const std::string& flags) {
  return test::run_cli("plan " + test::shell_quote(input) + " -o " +
                           test::shell_quote(out.string()) + " --no-render --quiet " + flags,
                       true, 120);
}

}  // namespace

TEST_CASE("settings cli: a count out of range exits 2 naming the flag and its range",
          "[cli][settings]") {
  test::TempDir dir;
  const auto out = dir.path() / "out";
  struct Case {
    std::string flags, message;
  };
  for (const Case& c : std::vector<Case>{
           {"--candidates -1",
            "error: invalid --candidates: must be an integer in [1, 1000000] "
            "(got '-1')"},
           {"--max-voxels -1", "error: invalid --max-voxels: must be an integer >= 1 (got '-1')"},
           {"--max-guards -1", "error: invalid --max-guards: must be an integer >= 1 (got '-1')"},
           {"--threads -1", "error: invalid --threads: must be an integer in [0, 4096] (got '-1')"},
           {"--seed 1e20", "error: invalid --seed: must be an integer >= 0 (got '1e20')"},
           {"--seed -1", "error: invalid --seed: must be an integer >= 0 (got '-1')"},
           {"--audit-points 2.5",
            "error: invalid --audit-points: must be an integer in [0, 100000000] (got '2.5')"},
       }) {
    INFO(c.flags);
    const auto r = plan_quiet(kScenes + "two_cubes.obj", out, "--max-range 3 " + c.flags);
    CHECK(r.exit_code == 2);
    CHECK(r.output == c.message + "\n");
    CHECK_FALSE(std::filesystem::exists(out / "plan.json"));
  }
  // The other commands' counts too.
  const auto audit = test::run_cli("audit " + test::shell_quote(kScenes + "two_cubes.obj") +
                                       " --viewpoints /nonexistent.csv --points -5",
                                   true);
  CHECK(audit.exit_code == 2);
  CHECK(audit.output.find("invalid --points: must be an integer") != std::string::npos);
  const auto batch = test::run_cli("batch " + test::shell_quote(kScenes + "two_cubes.obj") +
                                       " -o " + test::shell_quote(out.string()) + " --jobs -1",
                                   true);
  CHECK(batch.exit_code == 2);
  CHECK(batch.output.find("invalid --jobs: must be an integer") != std::string::npos);
}

TEST_CASE("settings cli: a config file's unknown key exits 2 naming the file and the key",
          "[cli][settings]") {
  test::TempDir dir;
  const auto config = dir.write("typo.toml", "max_range = 3\nmax_rnage = 4\n");
  const auto r = plan_quiet(kScenes + "two_cubes.obj", dir.path() / "out",
                            "--config " + test::shell_quote(config.string()));
  CHECK(r.exit_code == 2);
  CHECK(r.output == "error: " + config.string() +
                        ": line 2: unknown key 'max_rnage' (did you mean 'max_range'?)\n");
}

TEST_CASE("settings cli: config.toml replans to the same plan", "[cli][settings]") {
  test::TempDir dir;
  struct Run {
    std::string input, flags;
  };
  for (const Run& run : std::vector<Run>{
           {kScenes + "two_cubes.obj",
            "--max-range 3 --max-incidence 45 --patch-size 0.25 --seed 5 --max-guards 30 "
            "--closed --no-prune --candidates 12 --min-altitude 0.1 --views top"},
           {kScenes + "corridors.geojson", "--seed 3 --fov 120 --yaw fixed:45 --max-range 8"},
       }) {
    INFO(run.input << " " << run.flags);
    const auto first = dir.path() / "first", again = dir.path() / "again";
    std::filesystem::remove_all(first);
    std::filesystem::remove_all(again);
    REQUIRE(plan_quiet(run.input, first, run.flags).exit_code == 0);
    const auto config = dir.path() / "config.toml";
    std::filesystem::copy_file(first / "config.toml", config,
                               std::filesystem::copy_options::overwrite_existing);
    const auto r = plan_quiet(run.input, again, "--config " + test::shell_quote(config.string()));
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(read(first / "guards.csv") == read(again / "guards.csv"));
    CHECK(read(first / "path.csv") == read(again / "path.csv"));
    // A fixed point: the replan records the same settings.
    CHECK(read(first / "config.toml") == read(again / "config.toml"));
  }
}
