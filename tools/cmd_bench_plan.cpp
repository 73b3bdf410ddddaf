// `sightline bench plan INPUT...`: the throughput of planning a corpus, measured the way
// `sightline batch` plans it (tools/batch_run.hpp: reused workers or a `sightline plan` child
// per input, `--jobs` at once, the same flags and isolation), so the figure is what a user's
// batch sees.
#include <stdlib.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/cli_util.hpp"
#include "core/cpu_time.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "tools/batch_job.hpp"
#include "tools/batch_run.hpp"
#include "tools/child_process.hpp"
#include "tools/commands.hpp"

namespace sightline::cli {
namespace fs = std::filesystem;
namespace {

constexpr const char* kBenchSchema = "sightline.bench-plan/1";
// plan.json's stages (timings_ms), in pipeline order; "total" is their sum.
constexpr const char* kStages[] = {"load",    "bvh",  "patches",     "free_space", "guards",
                                   "roadmap", "tour", "guard_bound", "audit"};

struct BenchPlanFlags {
  BatchFlags batch;
  std::optional<std::string> outdir;
  std::size_t startup_runs = 5;
  bool json = false;
};

// Nearest-rank percentile of a non-empty sorted list: the smallest value with at least q of
// the values at or below it.
double percentile(const std::vector<double>& sorted, double q) {
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size(), std::max<std::size_t>(rank, 1)) - 1];
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Occlusion rays a plan counted: guard selection (its merge and multicover included), the pool
// LP bound's candidates and the audit.
double plan_rays(const nlohmann::json& plan) {
  double rays = 0.0;
  if (plan.contains("guard_stats")) rays += plan["guard_stats"].value("rays", 0.0);
  if (plan.contains("guard_bound") && plan["guard_bound"].contains("pool_lp")) {
    rays += plan["guard_bound"]["pool_lp"].value("rays", 0.0);
  }
  if (plan.contains("audit")) rays += plan["audit"].value("rays", 0.0);
  return rays;
}

// A failure's reason without the file's own path ("<file>" where it is quoted inside), so equal
// causes group together.
std::string reason_of(const io::BatchRow& row) {
  if (row.status == "timeout") return "timeout";
  std::string e = row.error;
  if (!row.input.empty() && e.rfind(row.input + ": ", 0) == 0) e.erase(0, row.input.size() + 2);
  for (std::size_t at; !row.input.empty() && (at = e.find(row.input)) != std::string::npos;) {
    e.replace(at, row.input.size(), "<file>");
  }
  while (!e.empty() && (e.back() == ' ' || e.back() == ':')) e.pop_back();
  return e.empty() ? "failed" : e;
}

// User + system time of every child process reaped so far (their own children included): the
// workers' start-up and idle time count too, not only the jobs' share.
double children_cpu_seconds() {
  struct rusage u {};
  ::getrusage(RUSAGE_CHILDREN, &u);
  const auto secs = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return secs(u.ru_utime) + secs(u.ru_stime);
}

// The process start-up alone: `sightline --version` as a child, the median of `runs`.
struct Startup {
  double wall_s = 0.0;
  double cpu_s = 0.0;
};
Startup measure_startup(std::size_t runs) {
  std::vector<double> wall, cpu;
  for (std::size_t i = 0; i < runs; ++i) {
    const ChildOutcome c = run_self({"--version"}, "/dev/null", 30.0, 2.0);
    if (c.kind != ChildOutcome::Kind::Exited || c.code != 0) continue;
    wall.push_back(c.seconds);
    cpu.push_back(c.cpu_seconds);
  }
  return {median(wall), median(cpu)};
}

// A fresh folder under the system's temporary folder, removed when this goes out of scope.
class ScratchFolder {
 public:
  ScratchFolder() {
    std::string pattern = (fs::temp_directory_path() / "sightline-bench-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) {
      throw InputError(pattern, "cannot create a scratch folder for the plans");
    }
    path_ = pattern;
  }
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

int run_bench_plan(BenchPlanFlags& f) {
  std::unique_ptr<ScratchFolder> scratch;
  if (!f.outdir) scratch = std::make_unique<ScratchFolder>();
  BatchPlanSettings settings;
  settings.outdir = f.outdir ? fs::path(*f.outdir) : scratch->path();
  settings.force = true;  // a benchmark plans every input, never reuses an earlier result

  const double cpu0 = process_cpu_seconds(), children0 = children_cpu_seconds();
  const BatchRun run = run_batch_plans(
      f.batch, settings, [](const std::vector<io::BatchRow>&) {},
      [](const std::vector<io::BatchRow>&, std::size_t, std::size_t) {});
  const double own_cpu_s = process_cpu_seconds() - cpu0;
  const double children_cpu_s = children_cpu_seconds() - children0;
  const Startup startup = measure_startup(f.startup_runs);

  std::size_t planned = 0, failed = 0;
  std::vector<double> seconds, cpu_seconds;
  double rays = 0.0, planned_cpu_s = 0.0, child_wall_s = 0.0, all_cpu_s = 0.0;
  std::size_t peak_rss = 0;
  std::map<std::string, double> stage_ms;
  std::map<std::string, std::size_t> reasons;
  nlohmann::ordered_json failures = nlohmann::ordered_json::array();
  nlohmann::ordered_json retries = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < run.rows.size(); ++i) {
    const io::BatchRow& row = run.rows[i];
    const BatchJobCost& cost = run.costs[i];
    seconds.push_back(row.seconds);
    cpu_seconds.push_back(cost.cpu_seconds);
    child_wall_s += row.seconds;
    all_cpu_s += cost.cpu_seconds;
    peak_rss = std::max(peak_rss, cost.peak_rss_bytes);
    if (!row.retried.empty()) retries.push_back({{"input", row.input}, {"reason", row.retried}});
    if (row.status == "ok" || row.status == "partial") {
      ++planned;
      planned_cpu_s += cost.cpu_seconds;
      if (const auto plan = read_json_file(settings.outdir / row.name / "plan.json")) {
        rays += plan_rays(*plan);
        const nlohmann::json t = plan->value("timings_ms", nlohmann::json::object());
        for (const char* s : kStages) stage_ms[s] += t.value(s, 0.0);
      }
    } else {
      ++failed;
      const std::string reason = reason_of(row);
      ++reasons[reason];
      failures.push_back({{"input", row.input}, {"status", row.status}, {"reason", reason}});
    }
  }
  std::sort(seconds.begin(), seconds.end());
  std::sort(cpu_seconds.begin(), cpu_seconds.end());
  const std::size_t n = run.rows.size();

  nlohmann::ordered_json j;
  j["schema"] = kBenchSchema;
  j["version"] = SIGHTLINE_VERSION_STRING;
  j["files"] = n;
  j["planned"] = planned;
  j["failed"] = failed;
  j["jobs"] = std::max<std::size_t>(1, f.batch.jobs ? f.batch.jobs : hardware_threads());
  j["wall_seconds"] = run.wall_seconds;
  j["files_per_minute"] =
      run.wall_seconds > 0 ? 60.0 * static_cast<double>(n) / run.wall_seconds : 0.0;
  // Per file: the child's wall time, start to exit (start-up, loading and writing included).
  j["seconds_per_file"] = {{"median", percentile(seconds, 0.5)},
                           {"p90", percentile(seconds, 0.9)},
                           {"max", seconds.back()}};
  j["cpu_seconds_per_file"] = {{"median", percentile(cpu_seconds, 0.5)},
                               {"p90", percentile(cpu_seconds, 0.9)}};
  // Everything the run cost: this process and every child (per-file jobs or reused workers).
  j["cpu_seconds"] = std::max(all_cpu_s, children_cpu_s) + own_cpu_s;
  j["files_per_worker"] = f.batch.files_per_worker;
  j["retried"] = run.retried;
  j["retries"] = retries;
  j["rays"] = rays;
  j["rays_per_cpu_second"] = planned_cpu_s > 0 ? rays / planned_cpu_s : 0.0;
  // Each stage's share of the children's summed wall time; "other" is the rest: process
  // start-up, argument checks, writing the outputs (and pictures, when drawn), exit.
  nlohmann::ordered_json share;
  double staged = 0.0;
  for (const char* s : kStages) {
    const double v = child_wall_s > 0 ? stage_ms[s] / 1000.0 / child_wall_s : 0.0;
    share[s] = v;
    staged += v;
  }
  share["other"] = child_wall_s > 0 ? std::max(0.0, 1.0 - staged) : 0.0;
  j["stage_share"] = share;
  j["peak_rss_bytes"] = peak_rss;
  j["startup_seconds"] = {{"wall", startup.wall_s}, {"cpu", startup.cpu_s}};
  j["seconds_per_file_over_startup"] =
      startup.wall_s > 0 ? percentile(seconds, 0.5) / startup.wall_s : 0.0;
  nlohmann::ordered_json by_reason = nlohmann::ordered_json::object();
  for (const auto& [reason, count] : reasons) by_reason[reason] = count;
  j["failures_by_reason"] = by_reason;
  j["failures"] = failures;
  j["machine"] = {{"cpu", cpu_model()}, {"hardware_threads", hardware_threads()}};

  if (f.json) {
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return kExitOk;
  }
  std::printf("files: %zu (%zu planned, %zu failed), %zu at once\n", n, planned, failed,
              j["jobs"].get<std::size_t>());
  std::printf("files per minute: %.1f (%.2f s wall, %.2f s cpu)\n",
              j["files_per_minute"].get<double>(), run.wall_seconds,
              j["cpu_seconds"].get<double>());
  if (f.batch.files_per_worker > 0) {
    std::printf("reused workers: up to %zu files each; %zu retried alone after a lost worker\n",
                f.batch.files_per_worker, run.retried);
  } else {
    std::printf("a process per file\n");
  }
  std::printf("seconds per file: median %.3f, p90 %.3f, max %.3f (cpu median %.3f)\n",
              percentile(seconds, 0.5), percentile(seconds, 0.9), seconds.back(),
              percentile(cpu_seconds, 0.5));
  std::printf("start-up: %.4f s wall, %.4f s cpu; median file / start-up: %.1f\n", startup.wall_s,
              startup.cpu_s, j["seconds_per_file_over_startup"].get<double>());
  std::printf("rays per cpu second: %.4g (%.4g rays)\n", j["rays_per_cpu_second"].get<double>(),
              rays);
  std::printf("peak rss: %.1f MiB\n", static_cast<double>(peak_rss) / (1024.0 * 1024.0));
  std::printf("stage share:");
  for (auto it = share.begin(); it != share.end(); ++it) {
    std::printf(" %s %.1f%%", it.key().c_str(), 100.0 * it.value().get<double>());
  }
  std::printf("\n");
  for (const auto& [reason, count] : reasons)
    std::printf("failed (%zu): %s\n", count, reason.c_str());
  return kExitOk;
}

}  // namespace

void register_bench_plan(CLI::App& bench, CommandRunner& runner) {
  auto f = std::make_shared<BenchPlanFlags>();
  CLI::App* sub = bench.add_subcommand(
      "plan",
      "Throughput of planning a corpus as `sightline batch` plans it: files per "
      "minute, seconds per file, rays per CPU second, stage shares, peak memory, "
      "failures by reason");
  add_batch_flags(*sub, f->batch);
  sub->add_option("-o,--output", f->outdir,
                  "Keep the plans in this folder (default: a scratch folder, removed after)");
  check_option(sub->add_option("--startup-runs", f->startup_runs,
                               "Runs of `sightline --version` that time the process start-up"),
               "startup_runs", true, between(1, 100));
  sub->add_flag("--json", f->json, "Print JSON (schema sightline.bench-plan/1)");
  sub->footer(
      "Exit status: 0 the benchmark ran (failed inputs are counted, not errors); 2 usage "
      "error; 1 it could not run.");
  sub->callback([&runner, f] { runner = [f] { return run_bench_plan(*f); }; });
}

}  // namespace sightline::cli
