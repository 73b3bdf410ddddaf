#include "tools/batch_run.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <mutex>
#include <sstream>

#include "app/cli_util.hpp"
#include "app/setting.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "io/did_you_mean.hpp"
#include "io/planar_file.hpp"
#include "tools/folder_lock.hpp"
#include "tools/plan_worker.hpp"

namespace sightline::cli {
namespace fs = std::filesystem;
using namespace sightline::app;
namespace {

// Guard selection inside a job may use this share of --time-limit; the rest is for loading
// before and the path after, so a slow file usually ends partial instead of killed.
constexpr double kGuardShareOfTimeLimit = 0.5;

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

bool is_true(const std::string& v) {
  return v == "1" || v == "true" || v == "yes" || v == "TRUE" || v == "True" || v == "YES";
}
bool is_false(const std::string& v) {
  return v == "0" || v == "false" || v == "no" || v == "FALSE" || v == "False" || v == "NO";
}

// Where a manifest cell is, for messages: "manifest m.csv: line 3, column 'max_range'".
std::string cell_place(const BatchInput& in, const std::string& column) {
  return "manifest " + in.manifest.string() + ": line " + std::to_string(in.line) + ", column '" +
         column + "'";
}

// The option a manifest column sets: "max_range" -> --max-range. Throws ParameterError naming
// the manifest, the line and the nearest plan option.
CLI::Option* column_option(const PlanFlagOptions& plan, const BatchInput& in,
                           const std::string& column) {
  std::string name = column;
  std::replace(name.begin(), name.end(), '_', '-');
  CLI::Option* o = plan.find(name);
  if (o == nullptr || name == "config" || name == "threads") {
    std::vector<std::string> known;
    for (const CLI::Option* x : plan.options) {
      std::string k = x->get_lnames().empty() ? std::string() : x->get_lnames().front();
      std::replace(k.begin(), k.end(), '-', '_');
      if (!k.empty() && k != "config" && k != "threads") known.push_back(k);
    }
    throw ParameterError("manifest " + in.manifest.string(),
                         "line " + std::to_string(in.line) + ": " +
                             io::unknown_name_reason("column", column, known) +
                             ": not a per-file plan option (use plan flag names, e.g. max_range)");
  }
  return o;
}

// Refuses a manifest cell the plan would refuse, before any job starts: the value is parsed by
// a scratch copy of the plan flags, with their range checks and choices.
void check_cell(const BatchInput& in, const std::string& column, const std::string& flag,
                const std::string& value) {
  CLI::App scratch;
  PlanFlags values;
  (void)add_plan_flags(scratch, values, PlanFlagSet{.time_limit = false});
  std::string reason;
  try {
    std::vector<std::string> args = {flag + "=" + value};
    scratch.parse(args);
    return;
  } catch (const ParameterError& e) {
    reason = e.message(cli_spelling(scratch));
    if (reason.rfind("invalid ", 0) == 0) reason.erase(0, 8);
  } catch (const CLI::ParseError& e) {
    reason = e.what();
    if (reason.find(flag) == std::string::npos) reason = flag + ": " + reason;
  }
  throw ParameterError(cell_place(in, column), reason);
}

bool names_option(const std::string& arg, const CLI::Option* o) {
  for (const auto& l : o->get_lnames()) {
    const std::string flag = "--" + l;
    if (arg == flag || arg.rfind(flag + "=", 0) == 0) return true;
  }
  return false;
}

// The `plan` flags for one input: the batch's plan flags, the per-file guard time limit, then
// the manifest's cells, which replace the batch's value (and the flags it excludes, so a
// per-file `units` can replace a batch-wide --scale).
std::vector<std::string> plan_parameters(const BatchFlags& f, const BatchInput& in) {
  std::vector<std::string> args = f.plan_options.given_arguments();
  const CLI::Option* threads = f.plan_options.find("threads");
  std::erase_if(args, [&](const std::string& a) { return names_option(a, threads); });
  if (f.time_limit) {
    args.push_back("--time-limit=" + number_text(kGuardShareOfTimeLimit * *f.time_limit));
  }
  for (const auto& [column, value] : in.overrides) {
    CLI::Option* o = column_option(f.plan_options, in, column);
    std::erase_if(args, [&](const std::string& a) {
      if (names_option(a, o)) return true;
      for (const CLI::Option* x : o->get_excludes()) {
        if (names_option(a, x)) return true;
      }
      return false;
    });
    const std::string flag = "--" + o->get_lnames().front();
    if (o->get_expected_max() == 0) {
      if (is_true(value))
        args.push_back(flag);
      else if (!is_false(value)) {
        throw ParameterError(cell_place(in, column), "expects true or false, got '" + value + "'");
      }
    } else {
      check_cell(in, column, flag, value);
      args.push_back(flag + "=" + value);
    }
  }
  return args;
}

}  // namespace

void add_batch_flags(CLI::App& sub, BatchFlags& f) {
  sub.add_option("inputs", f.inputs,
                 "Mesh files, folders (every mesh format inside, recursively; hidden entries "
                 "skipped) or manifests (.csv with a 'path' column and optional per-file plan "
                 "flag columns such as max_range, max_incidence, scale, units)")
      ->required();
  f.plan_options = add_plan_flags(sub, f.plan, PlanFlagSet{.time_limit = false});
  check_option(sub.add_option("--jobs", f.jobs, "Inputs planned at once (default: all cores)"),
               "jobs", true, between(0, 1024));
  check_option(sub.add_option("--time-limit", f.time_limit,
                              "Per-input wall-clock budget, seconds: guard selection stops at "
                              "half of it, and a job still running at the limit is killed "
                              "(status timeout)"),
               "time_limit", false, above(0.0));
  check_option(
      sub.add_option("--files-per-worker", f.files_per_worker,
                     "Inputs one worker process plans before a fresh one replaces it, so small "
                     "files do not each pay the process start-up; a worker that crashes or "
                     "passes the time limit costs only its current input, which is planned "
                     "again alone. 0: every input in a process of its own")
          ->capture_default_str(),
      "files_per_worker", true, between(0, 1000000));
}

BatchRun run_batch_plans(BatchFlags& f, const BatchPlanSettings& settings,
                         const std::function<void(const std::vector<io::BatchRow>&)>& started,
                         const std::function<void(const std::vector<io::BatchRow>&, std::size_t,
                                                  std::size_t)>& finished) {
  // Bad plan flags are the user's mistake, reported once here rather than once per input.
  (void)f.plan.mesh_flags.load_options();
  const fs::path& outdir = settings.outdir;
  std::error_code ec;
  fs::create_directories(outdir, ec);
  if (ec) throw InputError(outdir.string(), "cannot create the output folder: " + ec.message());
  // Two batches in one folder would both plan everything and overwrite each other's rows.
  const FolderLock folder_lock(outdir);

  const std::vector<BatchInput> all = collect_batch_inputs(f.inputs, outdir);
  if (all.empty()) throw ParameterError("INPUT", "no mesh files found");
  // The camera flags read differently for meshes (--fov H,V) and floor plans (--fov H).
  bool meshes = false, floor_plans = false;
  for (const auto& in : all) (io::is_planar_file(in.path) ? floor_plans : meshes) = true;
  if (meshes) (void)to_plan_options(f.plan);
  if (floor_plans) {
    (void)to_plan_options(f.plan, /*planar=*/true);
    (void)f.plan.camera.sector();
  }
  BatchRun run;
  run.all_inputs = all.size();
  std::vector<std::vector<std::string>> parameters;
  for (const auto& in : all) {
    if (!settings.shard.takes(in.index)) continue;
    parameters.push_back(plan_parameters(f, in));  // validates manifest columns up front
    run.inputs.push_back(in);
  }
  const std::vector<BatchInput>& mine = run.inputs;

  const std::size_t cores = hardware_threads();
  const std::size_t jobs = std::max<std::size_t>(1, f.jobs ? f.jobs : cores);
  BatchJobSettings base;
  base.outdir = outdir;
  // Without oversubscription: jobs running at once share the cores.
  base.threads =
      f.plan_options.find("threads")->count() > 0
          ? f.plan.threads
          : std::max<std::size_t>(1, cores / std::min(jobs, std::max<std::size_t>(mine.size(), 1)));
  base.time_limit_s = f.time_limit.value_or(0.0);
  base.force = settings.force;

  for (const auto& in : mine) {
    io::BatchRow r;
    r.index = in.index;
    r.input = in.path.string();
    r.name = in.name;
    run.rows.push_back(r);
  }
  run.costs.assign(mine.size(), BatchJobCost{});
  started(run.rows);

  std::mutex mutex;
  std::size_t done = 0, bad = 0;
  // One worker per job slot: at most `jobs` inputs run at once, so a free one always exists.
  std::vector<std::unique_ptr<PlanWorker>> workers;
  std::vector<PlanWorker*> idle;
  if (f.files_per_worker > 0) {
    for (std::size_t k = 0; k < std::min(jobs, mine.size()); ++k) {
      workers.push_back(std::make_unique<PlanWorker>(f.files_per_worker));
      idle.push_back(workers.back().get());
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  run_concurrently(mine.size(), jobs, [&](std::size_t i) {
    BatchJobSettings s = base;
    s.parameters = parameters[i];
    if (!workers.empty()) {
      std::lock_guard lock(mutex);
      s.worker = idle.back();
      idle.pop_back();
    }
    BatchJobCost cost;
    io::BatchRow row = run_batch_job(mine[i], s, &cost);
    std::lock_guard lock(mutex);
    if (s.worker) idle.push_back(s.worker);
    run.rows[i] = std::move(row);
    run.costs[i] = cost;
    ++done;
    run.retried += !run.rows[i].retried.empty();
    if (run.rows[i].status == "failed" || run.rows[i].status == "timeout") ++bad;
    finished(run.rows, done, bad);
  });
  workers.clear();  // ends and reaps the workers (their exit is part of the run)
  run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

}  // namespace sightline::cli
