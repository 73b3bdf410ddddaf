#pragma once
// A reused `sightline batch-worker` child process (tools/cmd_batch_worker.cpp) that plans one
// batch job after another, so a batch of small files pays the process start-up once per worker
// rather than once per file. Isolation stays per file: a worker that crashes, exits or passes
// the job's time limit is killed and forgotten, and the caller retries that job alone in a
// child of its own (tools/batch_job.cpp); the next job starts a fresh worker.
//
// The protocol, one JSON line each way over a socket pair (the worker's stdin and stdout):
//   job    {"args": ["plan", "-o", DIR, ..., "--", INPUT], "log": PATH}
//   answer {"exit": CODE, "cpu_seconds": S, "peak_rss_bytes": N}
// The worker writes the job's stdout and stderr to PATH (truncated), as run_self does.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tools/child_process.hpp"

namespace sightline::cli {

class PlanWorker {
 public:
  // A worker runs at most `files_per_worker` (>= 1) jobs, then is replaced by a fresh one
  // (bounds what a long-lived process can accumulate: heap fragmentation, caches).
  explicit PlanWorker(std::size_t files_per_worker);
  ~PlanWorker();  // ends the worker (end of input, then SIGKILL if it does not exit)
  PlanWorker(const PlanWorker&) = delete;
  PlanWorker& operator=(const PlanWorker&) = delete;

  // Runs `sightline ARGS` (a `plan` command line without argv[0]) in the worker, starting one if
  // none runs. On an answer: the outcome as run_self reports a process of its own (Exited with
  // the command's exit code; wall time measured here; CPU and peak RSS of this job as the worker
  // measured them). When the worker is lost instead (crashed, exited, no answer within
  // `time_limit_s` (<= 0: none), or it could not start): nullopt, `lost` says why, and the
  // worker has been killed and reaped.
  std::optional<ChildOutcome> run(const std::vector<std::string>& args,
                                  const std::filesystem::path& log, double time_limit_s,
                                  double grace_s, std::string& lost);

 private:
  bool start(std::string& error);
  // Kills (SIGTERM, then SIGKILL after `grace_s`) or, with `polite`, first closes the job
  // channel and waits `grace_s` for the worker to exit; reaps it. `warn`: a polite stop that
  // does not end in exit status 0 is a warning on stderr.
  ChildOutcome stop(bool polite, double grace_s, bool warn);

  std::size_t files_per_worker_;
  std::size_t files_ = 0;  // jobs the current worker has answered
  int pid_ = -1;
  int socket_ = -1;     // this end of the worker's stdin/stdout
  std::string buffer_;  // bytes read past the last answer's newline
};

}  // namespace sightline::cli
