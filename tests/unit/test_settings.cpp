// The settings table (app/setting.hpp, app/plan_flags.cpp): flags and keys spelled from the
// rows, range checks by name before any conversion, unknown config keys refused by file and
// key, and config.toml's lines read back to the same values.
#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

#include "app/plan_flags.hpp"
#include "core/error.hpp"
#include "io/config_file.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;
using namespace sightline::app;

namespace {

// Parses `args` (command-line order) as `sightline plan`'s flags.
PlanFlags parse_plan(std::vector<std::string> args) {
  CLI::App cli;
  PlanFlags f;
  add_plan_flags(cli, f);
  std::reverse(args.begin(), args.end());
  cli.parse(args);
  return f;
}

// The message of the ParameterError parsing `args` throws ("" when none), as the CLI spells it.
std::string refusal(std::vector<std::string> args) {
  CLI::App cli;
  PlanFlags f;
  add_plan_flags(cli, f);
  std::reverse(args.begin(), args.end());
  try {
    cli.parse(args);
  } catch (const ParameterError& e) {
    return e.message(cli_spelling(cli));
  }
  return "";
}

std::vector<std::string> plan_keys() {
  std::vector<std::string> keys;
  for (const auto& r : PlanFlags::settings()) keys.push_back(r.key);
  return keys;
}

}  // namespace

TEST_CASE("settings: a count out of its range is refused by name, not wrapped round",
          "[settings]") {
  CHECK(refusal({"--candidates", "-1"}) ==
        "invalid --candidates: must be an integer in [1, 1000000] (got '-1')");
  CHECK(refusal({"--candidates", "0"}) ==
        "invalid --candidates: must be an integer in [1, 1000000] (got '0')");
  CHECK(refusal({"--candidates", "1000001"}).find("--candidates") != std::string::npos);
  CHECK(refusal({"--seed", "-1"}) == "invalid --seed: must be an integer >= 0 (got '-1')");
  CHECK(refusal({"--seed", "1e20"}) == "invalid --seed: must be an integer >= 0 (got '1e20')");
  CHECK(refusal({"--threads", "2.5"}) ==
        "invalid --threads: must be an integer in [0, 4096] (got '2.5')");
  CHECK(refusal({"--threads", "-1"}).find("--threads") != std::string::npos);
  CHECK(refusal({"--max-voxels", "-1"}) ==
        "invalid --max-voxels: must be an integer >= 1 (got '-1')");
  CHECK(refusal({"--max-guards", "-1"}).find("--max-guards") != std::string::npos);
  CHECK(refusal({"--max-guards", "0x10"}).find("--max-guards") != std::string::npos);
  CHECK(refusal({"--audit-points", "-1"}).find("--audit-points") != std::string::npos);
  CHECK(refusal({"--resolve-pool", "-1"}).find("--resolve-pool") != std::string::npos);
  // Decimal, not octal: 010 is ten (CLI11 alone reads 8).
  CHECK(parse_plan({"--candidates", "010"}).candidates == 10);
  CHECK(parse_plan({"--candidates", "+7"}).candidates == 7);
  CHECK(parse_plan({"--seed", "18446744073709551615"}).seed == 18446744073709551615ull);
  CHECK(refusal({"--seed", "18446744073709551616"}) ==
        "invalid --seed: must be an integer >= 0 (got '18446744073709551616')");
}

TEST_CASE("settings: ParameterError carries the key, and each front end spells it", "[settings]") {
  CLI::App cli;
  PlanFlags f;
  add_plan_flags(cli, f);
  std::vector<std::string> args = {"-1", "--candidates"};  // CLI11's vector form: last first
  try {
    cli.parse(args);
    FAIL("accepted");
  } catch (const ParameterError& e) {
    CHECK(e.key() == "candidates");
    // Core's own text names the key (what Python shows); the CLI writes the flag.
    CHECK(std::string(e.what()) ==
          "invalid candidates: must be an integer in [1, 1000000] (got '-1')");
    CHECK(e.message(cli_spelling(cli)) ==
          "invalid --candidates: must be an integer in [1, 1000000] (got '-1')");
  }
  // References to other settings in the reason are spelled too; a key that is no option of the
  // command (a library argument) stays as it is.
  const ParameterError e("min_range", "must be smaller than {max_range} (see {piece_length})");
  CHECK(std::string(e.what()) ==
        "invalid min_range: must be smaller than max_range (see piece_length)");
  CHECK(e.message(cli_spelling(cli)) ==
        "invalid --min-range: must be smaller than --max-range (see piece_length)");
  CHECK(ParameterError("camera focal_length_mm", "must be positive").message(cli_spelling(cli)) ==
        "invalid --camera focal_length_mm: must be positive");
  // Warnings and other errors name settings the same way; each front end spells them.
  CHECK(spell_keys("check {scale} or {units}; {Not a key} {}", cli_spelling(cli)) ==
        "check --scale or --units; {Not a key} {}");
  CHECK(spell_keys("raise {time_limit}", [](const std::string& k) { return k; }) ==
        "raise time_limit");
  // In core's free text only plan settings are spelled: an object name's braces stay.
  CHECK(spell_plan_settings("check {scale}; objects {lid} faced away", cli_spelling(cli)) ==
        "check --scale; objects {lid} faced away");
  // A real check in core: SensorConstraints names both settings by key.
  SensorConstraints s;
  s.max_range = 1.0;
  s.min_range = 2.0;
  try {
    s.validate();
    FAIL("accepted");
  } catch (const ParameterError& err) {
    CHECK(err.key() == "min_range");
    CHECK(err.message(cli_spelling(cli)) ==
          "invalid --min-range: must be smaller than --max-range");
  }
}

TEST_CASE("settings: numbers are checked against open and closed bounds", "[settings]") {
  CHECK(refusal({"--coverage", "0"}) == "invalid --coverage: must be a number in (0, 1] (got '0')");
  CHECK(parse_plan({"--coverage", "1"}).coverage == 1.0);
  CHECK(refusal({"--coverage", "nan"}).find("--coverage") != std::string::npos);
  CHECK(refusal({"--max-incidence", "90.5"}) ==
        "invalid --max-incidence: must be a number in (0, 90] (got '90.5')");
  CHECK(parse_plan({"--max-incidence", "90"}).sensor.max_incidence_deg == 90.0);
  CHECK(refusal({"--clearance", "-0.1"}) ==
        "invalid --clearance: must be a number >= 0 (got '-0.1')");
  CHECK(parse_plan({"--clearance", "0"}).clearance == 0.0);
  // An infinite closed bound admits infinity: an unlimited range is a range.
  CHECK(parse_plan({"--max-range", "inf"}).sensor.max_range == kInf);
  CHECK(refusal({"--patch-size", "inf"}) ==
        "invalid --patch-size: must be a number > 0 (got 'inf')");
  CHECK(refusal({"--patch-size", "0"}) == "invalid --patch-size: must be a number > 0 (got '0')");
  CHECK(refusal({"--margin", "abc"}) == "invalid --margin: must be a number (got 'abc')");
  CHECK(refusal({"--margin", "0x10"}).find("--margin") != std::string::npos);
  CHECK(parse_plan({"--margin", "-2.5e-1"}).margin == -0.25);
  CHECK(refusal({"--time-limit", "0"}).find("(0, inf]") != std::string::npos);
}

TEST_CASE("settings: keys are unique and their flags are the keys with dashes", "[settings]") {
  CHECK(flag_of("patch_size") == "--patch-size");
  CHECK(flag_of("max_range") == "--max-range");
  std::set<std::string> keys;
  CLI::App cli;
  PlanFlags f;
  const auto options = add_plan_flags(cli, f).options;
  const auto& rows = PlanFlags::settings();
  REQUIRE(options.size() == rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    INFO(rows[i].key);
    CHECK(keys.insert(rows[i].key).second);
    CHECK(options[i]->get_name() == flag_of(rows[i].key));
    CHECK(rows[i].key.find_first_not_of("abcdefghijklmnopqrstuvwxyz_") == std::string::npos);
  }
  CHECK(keys.count("patch_size") == 1);
  CHECK(keys.count("max_voxels") == 1);
  // batch leaves out plan's --time-limit (it has its own).
  CLI::App without;
  PlanFlagSet batch;
  batch.time_limit = false;
  const auto batch_options = add_plan_flags(without, f, batch);
  CHECK(batch_options.find("time-limit") == nullptr);
  CHECK(batch_options.options.size() == rows.size() - 1);
}

TEST_CASE("settings: a config file's unknown key is refused with the file, line and a guess",
          "[settings]") {
  test::TempDir dir;
  const auto file = dir.write("typo.toml", "max_range = 3\n\nmax_rnage = 4\n");
  const auto keys = plan_keys();
  try {
    io::config_to_arguments(file, keys);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.file() == file.string());
    CHECK(e.reason() == "line 3: unknown key 'max_rnage' (did you mean 'max_range'?)");
  }
  // Far from every key: no guess.
  const auto far = dir.write("far.toml", "zzzzzzzz = 1\n");
  CHECK_THROWS_WITH(io::config_to_arguments(far, keys),
                    far.string() + ": line 1: unknown key 'zzzzzzzz'");
  // Dashes are the same key; without a key list every key passes (other commands' configs).
  const auto dashed = dir.write("dashed.toml", "max-range = 3\n");
  CHECK(io::config_to_arguments(dashed, keys) == std::vector<std::string>{"--max-range", "3"});
  CHECK(io::config_to_arguments(file).size() == 4);
}

TEST_CASE("settings: config.toml's lines read back to the values recorded", "[settings]") {
  const PlanFlags given = parse_plan({"--max-range",
                                      "3.5",
                                      "--coverage",
                                      "0.9",
                                      "--seed",
                                      "7",
                                      "--guards",
                                      "greedy",
                                      "--pool",
                                      "500",
                                      "--no-prune",
                                      "--workspace",
                                      "-1,-2,-3,4,5,6.25",
                                      "--views",
                                      "iso,top",
                                      "--enter-enclosed",
                                      "--max-guards",
                                      "12",
                                      "--fov",
                                      "60,45",
                                      "--yaw",
                                      "fixed:30",
                                      "--min-altitude",
                                      "0.5",
                                      "--start",
                                      "0,0,1"});
  for (const auto kind : {io::InputKind::Mesh, io::InputKind::FloorPlan}) {
    const std::string lines = recorded_settings(given, kind);
    INFO(lines);
    test::TempDir dir;
    const auto again = parse_plan(io::config_to_arguments(dir.write("config.toml", lines)));
    const PlanFlags defaults;
    std::size_t compared = 0;
    for (const auto& r : PlanFlags::settings()) {
      const Record rule = kind == io::InputKind::Mesh ? r.mesh : r.floor;
      if (!recorded(rule, slot_of(r, given), slot_of(r, defaults))) continue;
      if (r.record_if && !r.record_if(given)) continue;
      INFO(r.key);
      CHECK(toml_line(r.key, slot_of(r, given), r.numbers) ==
            toml_line(r.key, slot_of(r, again), r.numbers));
      ++compared;
    }
    CHECK(compared == static_cast<std::size_t>(std::count(lines.begin(), lines.end(), '\n')));
    CHECK(lines.find("seed = 7\n") != std::string::npos);
    CHECK(lines.find("max_guards = 12\n") != std::string::npos);
    CHECK(lines.find("yaw = \"fixed:30\"\n") != std::string::npos);
    const bool mesh = kind == io::InputKind::Mesh;
    CHECK((lines.find("pool = 500\n") != std::string::npos) == mesh);
    CHECK((lines.find("workspace = [-1, -2, -3, 4, 5, 6.25]\n") != std::string::npos) == mesh);
    CHECK(lines.find("fov = [60, 45]\n") != std::string::npos);
    CHECK((lines.find("enter_enclosed = true\n") != std::string::npos) == mesh);
    CHECK((lines.find("min_altitude = 0.5\n") != std::string::npos) == mesh);
    CHECK(lines.find("start = [0, 0, 1]\n") != std::string::npos);
    CHECK(lines.find("no_prune = true\n") != std::string::npos);
  }
  // Defaults are left out unless the rule records them always.
  const std::string defaults = recorded_settings(PlanFlags{}, io::InputKind::Mesh);
  CHECK(defaults.find("pool") == std::string::npos);
  CHECK(defaults.find("no_prune") == std::string::npos);
  CHECK(defaults.find("coverage = 0.98999999999999999\n") != std::string::npos);
  CHECK(defaults.find("candidates = 30\n") != std::string::npos);
}

TEST_CASE("settings: the free-space memory budget is MB, --max-voxels an error naming it",
          "[settings]") {
  CHECK(refusal({"--free-space-memory", "0.5"}) ==
        "invalid --free-space-memory: must be a number >= 1 (got '0.5')");
  CHECK(
      to_plan_options(parse_plan({"--free-space-memory", "250"}), false).free_space.memory_budget ==
      std::size_t{250'000'000});
  CHECK(to_plan_options(PlanFlags{}, false).free_space.memory_budget ==
        ReachableOptions::kDefaultMemoryBudget);
  try {
    to_plan_options(parse_plan({"--max-voxels", "50000000"}), false);
    FAIL("no error");
  } catch (const ParameterError& e) {
    CHECK(e.key() == "max_voxels");
    CHECK(std::string(e.what()).find("free_space_memory") != std::string::npos);
  }
  // config.toml records the budget only when it is not the default.
  PlanFlags used;
  CHECK(recorded_settings(used, io::InputKind::Mesh).find("free_space_memory") ==
        std::string::npos);
  used.free_space_memory_mb = 250;
  CHECK(recorded_settings(used, io::InputKind::Mesh).find("free_space_memory = 250\n") !=
        std::string::npos);
}
