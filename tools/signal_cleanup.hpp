#pragma once
// SIGINT / SIGTERM during a command: remove the temporary files of atomic writes in progress,
// then die of the same signal (so the parent still sees "killed by SIGINT/SIGTERM"). Finished
// output files are complete by construction (write_file_atomically renames them into place).

namespace sightline::cli {

void install_signal_cleanup();

}  // namespace sightline::cli
