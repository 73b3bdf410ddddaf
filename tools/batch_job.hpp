#pragma once
// One input of `sightline batch`: reuse its earlier outputs when nothing changed, otherwise run
// `sightline plan` on it in a child process (or a reused worker, tools/plan_worker.hpp) and turn
// the outcome into a summary row.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/batch_summary.hpp"
#include "tools/batch_inputs.hpp"
#include "tools/plan_worker.hpp"

namespace sightline::cli {

struct BatchJobSettings {
  std::filesystem::path outdir;
  // `plan` flags for this input (without the input, -o and --threads): what decides the result,
  // stored in batch.json to detect a changed configuration.
  std::vector<std::string> parameters;
  std::size_t threads = 1;     // --threads for the child
  double time_limit_s = 0.0;   // SIGTERM after this (<= 0: none)
  double grace_s = 2.0;        // then SIGKILL
  bool force = false;          // ignore earlier outputs
  // Plan in this reused worker process instead of a child of its own; if the worker is lost
  // mid-job the input is planned again alone (row.retried says why). nullptr: a child per input.
  PlanWorker* worker = nullptr;
};

// What the job's child process cost (all zero when an earlier result was reused).
struct BatchJobCost {
  double cpu_seconds = 0.0;        // user + system
  std::size_t peak_rss_bytes = 0;  // largest resident set
};

// Never throws for a bad input: every failure becomes the row's status and error.
// Writes OUTDIR/<name>/batch.json (hash, parameters, row) after the child finished.
io::BatchRow run_batch_job(const BatchInput& input, const BatchJobSettings& settings,
                           BatchJobCost* cost = nullptr);

// A child's JSON output (plan.json, batch.json), or nothing when it is missing or not JSON: a
// job that died mid-write is a failed row, not an error of the batch.
std::optional<nlohmann::json> read_json_file(const std::filesystem::path& file);

}  // namespace sightline::cli
