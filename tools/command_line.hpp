#pragma once
// The `sightline` command line as a function: builds the sub-commands afresh, expands
// `--config`, parses, runs the chosen command and maps its errors to exit codes. `main` calls it
// once; a batch worker (tools/cmd_batch_worker.cpp) calls it once per job, so each job parses
// into new flag values exactly as a `sightline plan` process of its own would.
#include <string>
#include <vector>

namespace sightline::cli {

// `args` as main's argv (args[0] is the program name). Returns the process exit code; error
// messages go to stderr ("error: ..."), usage and help to stdout as CLI11 prints them.
int run_command_line(std::vector<std::string> args);

}  // namespace sightline::cli
