// `sightline batch INPUT... -o OUTDIR`: plans many meshes. Each input runs as its own
// `sightline plan` child process (so a crash, hang or memory blow-up stays in its row), several
// at once; every finished input updates OUTDIR/summary.{csv,json} and index.html atomically.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "app/cli_util.hpp"
#include "core/error.hpp"
#include "tools/batch_report.hpp"
#include "tools/batch_run.hpp"
#include "tools/commands.hpp"
#include "tools/progress_bar.hpp"

namespace sightline::cli {
namespace fs = std::filesystem;
namespace {

struct BatchCommandFlags {
  BatchFlags batch;
  std::string outdir;
  bool force = false;
  std::optional<std::string> shard;
};

int run_batch(BatchCommandFlags& f) {
  BatchPlanSettings settings;
  settings.outdir = f.outdir;
  settings.shard = f.shard ? parse_shard(*f.shard) : Shard{};
  settings.force = f.force;
  const fs::path outdir = f.outdir;
  const auto folder_of = [&](const io::BatchRow& r) { return outdir / r.name; };
  std::unique_ptr<ProgressBar> progress;
  const BatchRun run = run_batch_plans(
      f.batch, settings,
      [&](const std::vector<io::BatchRow>& rows) {
        write_batch_summary(outdir, rows, folder_of);
        progress = std::make_unique<ProgressBar>(rows.size(), stderr_is_terminal());
        progress->update(0, 0);
      },
      [&](const std::vector<io::BatchRow>& rows, std::size_t done, std::size_t bad) {
        try {
          write_batch_summary(outdir, rows, folder_of);
        } catch (const Error& e) {
          // Retried after the next input, and finally below; every job's own folder is intact.
          std::fprintf(stderr, "\nwarning: %s\n", e.what());
        }
        progress->update(done, bad);
      });
  const std::vector<io::BatchRow>& rows = run.rows;
  const Shard& shard = settings.shard;
  const std::size_t all_inputs = run.all_inputs;
  progress->finish();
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
  if (shard.n > 1)
    std::cout << " (shard " << shard.k << "/" << shard.n << " of " << all_inputs << ")";
  std::cout << ": " << ok << " ok, " << partial << " partial, " << failed << " failed, " << timeout
            << " timeout";
  if (reused) std::cout << " (" << reused << " unchanged, reused)";
  std::cout << "\nsummary: " << (outdir / "summary.csv").string() << "\n"
            << "index: " << (outdir / "index.html").string() << "\n";
  return failed + timeout > 0 ? kExitSomeFailed : kExitOk;
}

}  // namespace

void register_batch(CLI::App& app, CommandRunner& runner) {
  auto f = std::make_shared<BatchCommandFlags>();
  CLI::App* sub = app.add_subcommand(
      "batch", "Plan many meshes: files, folders (recursive) and CSV manifests");
  add_batch_flags(*sub, f->batch);
  sub->add_option("-o,--output", f->outdir,
                  "Output folder: one sub-folder per input, summary.csv, summary.json, index.html")
      ->required();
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
