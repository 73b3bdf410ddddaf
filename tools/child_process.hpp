#pragma once
// Running one `sightline` sub-command as a child process with a wall-clock limit, so a crash,
// hang or runaway allocation in one batch job cannot take the batch (or other jobs) with it.
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace sightline::cli {

struct ChildOutcome {
  enum class Kind { Exited, Signaled, TimedOut, NotStarted };
  Kind kind = Kind::NotStarted;
  int code = 0;          // exit status (Exited) or signal number (Signaled, TimedOut)
  double seconds = 0.0;  // wall time from start to reaping
  double cpu_seconds = 0.0;        // the child's user + system time (its threads included)
  std::size_t peak_rss_bytes = 0;  // the child's largest resident set
  std::string error;     // NotStarted: why
};

// Runs this executable (/proc/self/exe) with `args` (without argv[0]); stdin is /dev/null,
// stdout and stderr go to `log` (truncated). After `time_limit_s` (<= 0: none) the child gets
// SIGTERM and, `grace_s` later, SIGKILL. It also dies with SIGKILL if this process dies first.
// Its environment is this process's, plus GLIBC_TUNABLES glibc.malloc.hugetlb=1 (huge pages for
// malloc's large blocks) unless GLIBC_TUNABLES already sets glibc.malloc.hugetlb.
// Thread-safe; blocks until the child has been reaped.
ChildOutcome run_self(const std::vector<std::string>& args, const std::filesystem::path& log,
                      double time_limit_s, double grace_s);

// The lower half of run_self, for children that talk over pipes (tools/plan_worker.hpp).
// Starts this executable with `args`; the child's stdin, stdout and stderr are `in`, `out` and
// `err` (descriptors of this process, usually close-on-exec so that no other child inherits
// them); environment and parent-death signal as run_self. Returns the pid, or -1 with `error`.
int spawn_self(const std::vector<std::string>& args, int in, int out, int err, std::string& error);

// Waits for child `pid`, started at `started` (steady clock): after `time_limit_s` (<= 0: none)
// SIGTERM and, `grace_s` later, SIGKILL. Reaps it and reports as run_self.
ChildOutcome wait_for_child(int pid, std::chrono::steady_clock::time_point started,
                            double time_limit_s, double grace_s);

// "SIGSEGV" etc.
std::string signal_name(int sig);

}  // namespace sightline::cli
