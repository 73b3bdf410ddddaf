// The `sightline` command line: parses, dispatches to one command, maps errors to exit codes.
#include <iostream>

#include "core/error.hpp"
#include "tools/commands.hpp"

int main(int argc, char** argv) {
  using namespace sightline::cli;
  CLI::App app{"Sightline: inspection path planning over 3D models"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("sightline ") + SIGHTLINE_VERSION_STRING);
  CommandRunner runner;
  register_info(app, runner);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  try {
    return runner ? runner() : kExitUsage;
  } catch (const sightline::ParameterError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const sightline::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitInputFailure;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory\n";
    return kExitInputFailure;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitInputFailure;
  }
}
