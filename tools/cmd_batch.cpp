// `sightline batch INPUT... -o OUTDIR`: plans many meshes. Each input runs as its own
// `sightline plan` child process (so a crash, hang or memory blow-up stays in its row), several
// at once; every finished input updates OUTDIR/summary.{csv,json} and index.html atomically.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>

#include "app/cli_util.hpp"
#include "app/plan_flags.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "io/planar_file.hpp"
#include "tools/batch_inputs.hpp"
#include "tools/batch_job.hpp"
#include "tools/batch_report.hpp"
#include "tools/commands.hpp"
#include "tools/progress_bar.hpp"

namespace sightline::cli {
namespace fs = std::filesystem;
namespace {

// Guard selection inside a job may use this share of --time-limit; the rest is for loading
// before and the path after, so a slow file usually ends partial instead of killed.
constexpr double kGuardShareOfTimeLimit = 0.5;

struct BatchFlags {
  std::vector<std::string> inputs;
  std::string outdir;
  PlanFlags plan;
  PlanFlagOptions plan_options;
  std::size_t jobs = 0;
  std::optional<double> time_limit;
  bool force = false;
  std::optional<std::string> shard;
};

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

// The option a manifest column sets: "max_range" -> --max-range. Throws ParameterError.
CLI::Option* column_option(const PlanFlagOptions& plan, const std::string& column) {
  std::string name = column;
  std::replace(name.begin(), name.end(), '_', '-');
  CLI::Option* o = plan.find(name);
  if (o == nullptr || name == "config" || name == "threads") {
    throw ParameterError("manifest column '" + column + "'",
                         "is not a per-file plan option (use plan flag names, e.g. max_range)");
  }
  return o;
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
    CLI::Option* o = column_option(f.plan_options, column);
    std::erase_if(args, [&](const std::string& a) {
      if (names_option(a, o)) return true;
      for (const CLI::Option* x : o->get_excludes()) {
        if (names_option(a, x)) return true;
      }
      return false;
    });
    const std::string flag = "--" + o->get_lnames().front();
    if (o->get_expected_max() == 0) {
      if (is_true(value)) args.push_back(flag);
      else if (!is_false(value)) {
        throw ParameterError("manifest column '" + column + "'",
                             "expects true or false, got '" + value + "'");
      }
    } else {
      args.push_back(flag + "=" + value);
    }
  }
  return args;
}

int run_batch(BatchFlags& f) {
  // Bad plan flags are the user's mistake, reported once here rather than once per input.
  (void)f.plan.mesh_flags.load_options();
  const Shard shard = f.shard ? parse_shard(*f.shard) : Shard{};
  const fs::path outdir = f.outdir;
  std::error_code ec;
  fs::create_directories(outdir, ec);
  if (ec) throw InputError(outdir.string(), "cannot create the output folder: " + ec.message());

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
  std::vector<BatchInput> mine;
  std::vector<std::vector<std::string>> parameters;
  for (const auto& in : all) {
    if (!shard.takes(in.index)) continue;
    parameters.push_back(plan_parameters(f, in));  // validates manifest columns up front
    mine.push_back(in);
  }

  const std::size_t cores = hardware_threads();
  const std::size_t jobs = std::max<std::size_t>(1, f.jobs ? f.jobs : cores);
  BatchJobSettings base;
  base.outdir = outdir;
  // Without oversubscription: jobs running at once share the cores.
  base.threads = f.plan_options.find("threads")->count() > 0
                     ? f.plan.threads
                     : std::max<std::size_t>(1, cores / std::min(jobs, std::max<std::size_t>(mine.size(), 1)));
  base.time_limit_s = f.time_limit.value_or(0.0);
  base.force = f.force;

  std::vector<io::BatchRow> rows;
  for (const auto& in : mine) {
    io::BatchRow r;
    r.index = in.index;
    r.input = in.path.string();
    r.name = in.name;
    rows.push_back(r);
  }
  const auto folder_of = [&](const io::BatchRow& r) { return outdir / r.name; };
  write_batch_summary(outdir, rows, folder_of);

  std::mutex mutex;
  std::size_t done = 0, bad = 0;
  ProgressBar progress(mine.size(), stderr_is_terminal());
  progress.update(0, 0);
  run_concurrently(mine.size(), jobs, [&](std::size_t i) {
    BatchJobSettings s = base;
    s.parameters = parameters[i];
    io::BatchRow row = run_batch_job(mine[i], s);
    std::lock_guard lock(mutex);
    rows[i] = std::move(row);
    ++done;
    if (rows[i].status == "failed" || rows[i].status == "timeout") ++bad;
    try {
      write_batch_summary(outdir, rows, folder_of);
    } catch (const Error& e) {
      // Retried after the next input, and finally below; every job's own folder is intact.
      std::fprintf(stderr, "\nwarning: %s\n", e.what());
    }
    progress.update(done, bad);
  });
  progress.finish();
  write_batch_summary(outdir, rows, folder_of);

  std::size_t ok = 0, partial = 0, failed = 0, timeout = 0, reused = 0;
  for (const auto& r : rows) {
    ok += r.status == "ok";
    partial += r.status == "partial";
    failed += r.status == "failed";
    timeout += r.status == "timeout";
    reused += r.skipped;
  }
  std::cout << rows.size() << " inputs";
  if (shard.n > 1) std::cout << " (shard " << shard.k << "/" << shard.n << " of " << all.size() << ")";
  std::cout << ": " << ok << " ok, " << partial << " partial, " << failed << " failed, " << timeout
            << " timeout";
  if (reused) std::cout << " (" << reused << " unchanged, reused)";
  std::cout << "\nsummary: " << (outdir / "summary.csv").string() << "\n"
            << "index: " << (outdir / "index.html").string() << "\n";
  return failed + timeout > 0 ? kExitSomeFailed : kExitOk;
}

}  // namespace

void register_batch(CLI::App& app, CommandRunner& runner) {
  auto f = std::make_shared<BatchFlags>();
  CLI::App* sub = app.add_subcommand(
      "batch", "Plan many meshes: files, folders (recursive) and CSV manifests");
  sub->add_option("inputs", f->inputs,
                  "Mesh files, folders (every mesh format inside, recursively; hidden entries "
                  "skipped) or manifests (.csv with a 'path' column and optional per-file plan "
                  "flag columns such as max_range, max_incidence, scale, units)")
      ->required();
  sub->add_option("-o,--output", f->outdir,
                  "Output folder: one sub-folder per input, summary.csv, summary.json, index.html")
      ->required();
  f->plan_options = add_plan_flags(*sub, f->plan, PlanFlagSet{.time_limit = false});
  check_option(sub->add_option("--jobs", f->jobs, "Inputs planned at once (default: all cores)"),
               "jobs", true, between(0, 1024));
  check_option(sub->add_option("--time-limit", f->time_limit,
                               "Per-input wall-clock budget, seconds: guard selection stops at "
                               "half of it, and a job still running at the limit is killed "
                               "(status timeout)"),
               "time_limit", false, above(0.0));
  sub->add_flag("--force", f->force, "Plan every input again, even if unchanged since the last run");
  sub->add_option("--shard", f->shard,
                  "K/N: take only every N-th input starting at the K-th (of the sorted list); "
                  "join shard folders with `sightline batch-merge`");
  sub->footer(
      "Exit status: 0 every input ok or partial; 3 some inputs failed or timed out (see "
      "summary.csv); 2 usage error; 1 the batch itself failed (e.g. OUTDIR not writable).");
  sub->callback([&runner, f] { runner = [f] { return run_batch(*f); }; });
}

}  // namespace sightline::cli
