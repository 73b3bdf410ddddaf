#pragma once
// What `sightline batch` and `sightline bench plan` share: the inputs and plan flags they take,
// the per-input `plan` parameters (batch flags, then a manifest's cells), and running every input
// as its own `sightline plan` child process, several at once.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/plan_flags.hpp"
#include "io/batch_summary.hpp"
#include "tools/batch_inputs.hpp"
#include "tools/batch_job.hpp"

namespace sightline::cli {

struct BatchFlags {
  std::vector<std::string> inputs;
  app::PlanFlags plan;
  app::PlanFlagOptions plan_options;
  std::size_t jobs = 0;
  std::optional<double> time_limit;
  // Inputs one reused worker process plans before it is replaced; 0: a process per input.
  std::size_t files_per_worker = 32;
};

// Registers INPUT..., the plan flags, --jobs, --time-limit and --files-per-worker on `sub`.
void add_batch_flags(CLI::App& sub, BatchFlags& f);

struct BatchPlanSettings {
  std::filesystem::path outdir;  // one sub-folder per input
  Shard shard;
  bool force = false;  // plan again even when unchanged (batch_job.hpp)
};

struct BatchRun {
  std::size_t all_inputs = 0;       // before sharding
  std::vector<BatchInput> inputs;   // this shard's, in order
  std::vector<io::BatchRow> rows;   // one per input
  std::vector<BatchJobCost> costs;  // one per input (zero for a reused row)
  std::size_t retried = 0;          // inputs planned again alone after their worker was lost
  double wall_seconds = 0.0;        // the jobs' phase, start to end
};

// Checks the flags (usage errors throw ParameterError before any child runs), collects the
// inputs and plans them in child processes, `jobs` at once: reused workers
// (tools/plan_worker.hpp) unless files_per_worker is 0, else a `sightline plan` child per input.
// `started(rows)` is called once before the first job with every row pending; `finished(rows, done,
// bad)` after each job, serialised (rows holds every result so far; bad counts failed and timed-out
// rows).
BatchRun run_batch_plans(BatchFlags& f, const BatchPlanSettings& settings,
                         const std::function<void(const std::vector<io::BatchRow>&)>& started,
                         const std::function<void(const std::vector<io::BatchRow>&, std::size_t,
                                                  std::size_t)>& finished);

}  // namespace sightline::cli
