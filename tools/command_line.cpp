// The `sightline` command line: parses, dispatches to one command, maps errors to exit codes.
#include "tools/command_line.hpp"

#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "app/plan_flags.hpp"
#include "app/setting.hpp"
#include "core/error.hpp"
#include "io/config_file.hpp"
#include "tools/commands.hpp"

namespace sightline::cli {
namespace {

// The keys a config file may hold for sub-command `name`: its long options, '_' for '-'.
std::vector<std::string> config_keys(const CLI::App& app, const std::string& name) {
  std::vector<std::string> keys;
  const auto named = [&](const CLI::App* sub) { return sub->get_name() == name; };
  for (const CLI::App* sub : app.get_subcommands(named)) {
    for (const CLI::Option* o : sub->get_options()) {
      for (std::string l : o->get_lnames()) {
        std::replace(l.begin(), l.end(), '-', '_');
        if (l != "help" && l != "config") keys.push_back(l);
      }
    }
  }
  return keys;
}

// `--config FILE` anywhere after the sub-command: the file's flags are inserted right after the
// sub-command's name, so flags on the command line (parsed later) override them. A key the
// sub-command does not take is an error naming the file and the key.
std::vector<std::string> with_config_flags(std::vector<std::string> args, const CLI::App& app) {
  const std::vector<std::string> known =
      args.size() > 1 ? config_keys(app, args[1]) : std::vector<std::string>{};
  for (std::size_t i = 2; i < args.size(); ++i) {
    std::string file;
    if (args[i] == "--config" && i + 1 < args.size())
      file = args[i + 1];
    else if (args[i].rfind("--config=", 0) == 0)
      file = args[i].substr(9);
    if (file.empty()) continue;
    const auto extra = io::config_to_arguments(file, known);
    args.insert(args.begin() + 2, extra.begin(), extra.end());
    break;
  }
  return args;
}

}  // namespace

int run_command_line(std::vector<std::string> argv_text) {
  CLI::App app{"Sightline: inspection path planning over 3D models"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("sightline ") + SIGHTLINE_VERSION_STRING);
  CommandRunner runner;
  register_info(app, runner);
  register_visibility(app, runner);
  register_bench(app, runner);
  register_plan(app, runner);
  register_render(app, runner);
  register_audit(app, runner);
  register_batch(app, runner);
  register_batch_merge(app, runner);
  register_export(app, runner);
  register_batch_worker(app, runner);
  std::vector<std::string> args;
  try {
    args = with_config_flags(argv_text, app);
  } catch (const sightline::Error& e) {
    // Core names settings as {key} (core/error.hpp); the command line spells them as flags.
    std::cerr << "error: "
              << sightline::app::spell_plan_settings(e.what(), sightline::app::cli_spelling(app))
              << "\n";
    return kExitUsage;
  }
  std::vector<char*> argv_expanded;
  for (auto& a : args) argv_expanded.push_back(a.data());
  try {
    app.parse(static_cast<int>(argv_expanded.size()), argv_expanded.data());
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  } catch (const sightline::ParameterError& e) {
    // A setting's range check (app/setting.hpp) refuses a value while parsing.
    std::cerr << "error: " << e.message(sightline::app::cli_spelling(app)) << "\n";
    return kExitUsage;
  }
  try {
    return runner ? runner() : kExitUsage;
  } catch (const sightline::ParameterError& e) {
    // Core names the setting (patch_size); the command line spells it (--patch-size).
    std::cerr << "error: " << e.message(sightline::app::cli_spelling(app)) << "\n";
    return kExitUsage;
  } catch (const sightline::Error& e) {
    // Core names settings as {key} (core/error.hpp); the command line spells them as flags.
    std::cerr << "error: "
              << sightline::app::spell_plan_settings(e.what(), sightline::app::cli_spelling(app))
              << "\n";
    return kExitInputFailure;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory\n";
    return kExitInputFailure;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitInputFailure;
  }
}

}  // namespace sightline::cli
