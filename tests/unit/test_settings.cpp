// The settings table (app/setting.hpp, app/plan_flags.cpp): range checks by name before any
// conversion, and config.toml's lines read back to the same values.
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

std::string refusal(const std::vector<std::string>& args) {
  try {
    parse_plan(args);
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("settings: a count below its range is refused by name, not wrapped round",
          "[settings]") {
  CHECK(refusal({"--candidates", "-1"}) ==
        "invalid --candidates: must be an integer >= 1 (got '-1')");
  CHECK(refusal({"--candidates", "0"}) ==
        "invalid --candidates: must be an integer >= 1 (got '0')");
  CHECK(refusal({"--seed", "-1"}) == "invalid --seed: must be an integer >= 0 (got '-1')");
  CHECK(refusal({"--threads", "2.5"}) == "invalid --threads: must be an integer >= 0 (got '2.5')");
  CHECK(refusal({"--max-guards", "0x10"}).find("--max-guards") != std::string::npos);
  // Decimal, not octal: 010 is ten.
  CHECK(parse_plan({"--candidates", "010"}).candidates == 10);
  CHECK(parse_plan({"--seed", "18446744073709551615"}).seed == 18446744073709551615ull);
  CHECK_FALSE(refusal({"--seed", "18446744073709551616"}).empty());
}

TEST_CASE("settings: numbers are checked against open and closed bounds", "[settings]") {
  CHECK(refusal({"--coverage", "0"}) == "invalid --coverage: must be a number in (0, 1] (got '0')");
  CHECK(parse_plan({"--coverage", "1"}).coverage == 1.0);
  CHECK(refusal({"--coverage", "nan"}).find("--coverage") != std::string::npos);
  CHECK(refusal({"--max-incidence", "90.5"}).find("(0, 90]") != std::string::npos);
  CHECK(refusal({"--clearance", "-0.1"}) ==
        "invalid --clearance: must be a number >= 0 (got '-0.1')");
  // An infinite closed bound admits infinity: an unlimited range is a range.
  CHECK(parse_plan({"--max-range", "inf"}).sensor.max_range == kInf);
  CHECK_FALSE(refusal({"--patch-size", "inf"}).empty());
  CHECK(refusal({"--patch-size", "0"}) == "invalid --patch-size: must be a number > 0 (got '0')");
  CHECK(refusal({"--margin", "abc"}) == "invalid --margin: must be a number (got 'abc')");
}

TEST_CASE("settings: keys are unique and their flags are the keys with dashes", "[settings]") {
  std::set<std::string> keys;
  CLI::App cli;
  PlanFlags f;
  const auto options = add_plan_flags(cli, f).options;
  const auto& rows = PlanFlags::settings();
  REQUIRE(options.size() == rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    CHECK(keys.insert(rows[i].key).second);
    CHECK(options[i]->get_name() == flag_of(rows[i].key));
    CHECK(rows[i].key.find('-') == std::string::npos);
  }
  CHECK(flag_of("patch_size") == "--patch-size");
  PlanFlagSet batch;
  batch.time_limit = false;
  CLI::App without;
  CHECK(add_plan_flags(without, f, batch).find("time-limit") == nullptr);
}

TEST_CASE("settings: config.toml's lines read back to the values recorded", "[settings]") {
  const PlanFlags given = parse_plan({"--max-range", "3.5", "--coverage", "0.9", "--seed", "7",
                                      "--guards", "greedy", "--pool", "500", "--no-prune",
                                      "--workspace", "-1,-2,-3,4,5,6.25", "--views", "iso,top",
                                      "--enter-enclosed", "--max-guards", "12"});
  for (const auto kind : {io::InputKind::Mesh, io::InputKind::FloorPlan}) {
    const std::string lines = recorded_settings(given, kind);
    test::TempDir dir;
    const auto again = parse_plan(io::config_to_arguments(dir.write("config.toml", lines)));
    PlanFlags a = given, b = again, d;
    for (const auto& r : PlanFlags::settings()) {
      const Record rule = kind == io::InputKind::Mesh ? r.mesh : r.floor;
      if (!recorded(rule, r.slot(a), r.slot(d)) || (r.record_if && !r.record_if(a))) continue;
      INFO(r.key);
      CHECK(toml_line(r.key, r.slot(a), r.numbers) == toml_line(r.key, r.slot(b), r.numbers));
    }
    CHECK(lines.find("seed = 7\n") != std::string::npos);
    CHECK(lines.find("max_guards = 12\n") != std::string::npos);
    CHECK((lines.find("pool = 500\n") != std::string::npos) == (kind == io::InputKind::Mesh));
    CHECK((lines.find("workspace = [-1, -2, -3, 4, 5, 6.25]\n") != std::string::npos) ==
          (kind == io::InputKind::Mesh));
  }
  // Defaults are left out unless the rule records them always.
  const std::string defaults = recorded_settings(PlanFlags{}, io::InputKind::Mesh);
  CHECK(defaults.find("pool") == std::string::npos);
  CHECK(defaults.find("no_prune") == std::string::npos);
  CHECK(defaults.find("coverage = 0.98999999999999999\n") != std::string::npos);
}
