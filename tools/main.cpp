// The `sightline` executable: signal clean-up, then the command line (tools/command_line.hpp).
#include <string>
#include <vector>

#include "tools/command_line.hpp"
#include "tools/signal_cleanup.hpp"

int main(int argc, char** argv) {
  sightline::cli::install_signal_cleanup();
  return sightline::cli::run_command_line(std::vector<std::string>(argv, argv + argc));
}
