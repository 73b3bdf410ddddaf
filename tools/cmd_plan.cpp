// `sightline plan MESH -o OUTDIR`: the main job. Loads, plans guards, writes plan.json,
// guards.csv and the effective configuration into OUTDIR (each file atomically).
#include <filesystem>
#include <iostream>
#include <memory>

#include "core/error.hpp"
#include "core/planner.hpp"
#include "tools/cli_util.hpp"
#include "tools/commands.hpp"
#include "tools/plan_job.hpp"
#include "tools/sensor_flags.hpp"

namespace sightline::cli {
namespace {

struct PlanFlags {
  std::string mesh;
  std::string outdir;
  std::string config;
  SensorFlags sensor;
  MeshFlags mesh_flags;
  double coverage = 0.99;
  std::size_t candidates = GuardOptions{}.candidates;
  std::optional<std::string> workspace;
  std::optional<double> margin;
  double clearance = 0.0;
  std::uint64_t seed = 1;
  std::size_t threads = 0;
  std::optional<std::size_t> max_guards;
  std::optional<double> time_limit;
  std::string guards = "randomized";
  std::string sampling = "rays";
  std::size_t pool = 20'000;
  bool no_prune = false;
  bool no_render = false;
  std::optional<std::string> start;
  bool closed = false;
};

PlanOptions to_plan_options(const PlanFlags& f) {
  PlanOptions o;
  o.sensor = f.sensor.constraints();
  o.guards.coverage_target = f.coverage;
  o.guards.candidates = f.candidates;
  o.guards.seed = f.seed;
  if (f.max_guards) o.guards.max_guards = *f.max_guards;
  if (f.time_limit) o.guards.time_limit_s = *f.time_limit;
  o.guards.sampling =
      f.sampling == "rejection" ? CandidateSampling::Rejection : CandidateSampling::RayShooting;
  o.guards.prune = !f.no_prune;
  o.method = f.guards == "greedy" ? GuardMethod::Greedy : GuardMethod::Randomized;
  o.greedy_pool = f.pool;
  // PlanOptions reads 0 as "default"; a 0 the user typed is a mistake, not a request for it.
  if (f.sensor.patch_size && !(*f.sensor.patch_size > 0.0)) {
    throw ParameterError("--patch-size", "must be a positive number of metres");
  }
  o.patch_size = f.sensor.patch_size.value_or(0.0);
  if (f.workspace) o.workspace = parse_box(*f.workspace, "--workspace");
  o.margin = f.margin.value_or(-1.0);
  o.clearance = f.clearance;
  o.threads = f.threads;
  if (f.start) o.start = parse_vec3(*f.start, "--start");
  o.closed = f.closed;
  o.validate();
  return o;
}

int run_plan(const PlanFlags& f) {
  PlanJob job;
  job.mesh = f.mesh;
  job.outdir = f.outdir;
  job.options = to_plan_options(f);
  job.load = f.mesh_flags.load_options();
  job.render = !f.no_render;
  job.show_progress = stderr_is_terminal();
  const PlanJobOutcome r = run_plan_job(job);
  std::cout << "status: " << r.status << "\n"
            << "guards: " << r.guards << "\n"
            << "coverage: " << r.coverage << " of the surface, " << r.coverage_of_reachable
            << " of the reachable surface\n"
            << "path length: " << r.path_length << " m"
            << (r.unreachable_guards ? ", " + std::to_string(r.unreachable_guards) + " guards unreachable" : "")
            << "\n"
            << "plan: " << (job.outdir / "plan.json").string() << "\n";
  return kExitOk;
}

}  // namespace

void register_plan(CLI::App& app, CommandRunner& runner) {
  auto f = std::make_shared<PlanFlags>();
  CLI::App* sub = app.add_subcommand("plan", "Plan guards (and the inspection path) for a mesh");
  // A flag given twice (config file, then command line) keeps its last value.
  sub->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  sub->add_option("mesh", f->mesh, "Mesh file (any format assimp reads)")->required();
  sub->add_option("-o,--output", f->outdir, "Output folder")->required();
  sub->add_option("--config", f->config,
                  "TOML file of flag values (keys: flag names, '_' for '-'); flags given on the "
                  "command line win");
  f->sensor.add_to(*sub);
  f->mesh_flags.add_to(*sub);
  sub->add_option("--coverage", f->coverage, "Coverage target, fraction of reachable area");
  sub->add_option("--candidates", f->candidates, "Candidates scored per round (k)");
  auto* ws = sub->add_option("--workspace", f->workspace, "xmin,ymin,zmin,xmax,ymax,zmax");
  auto* margin = sub->add_option(
      "--margin", f->margin,
      "Workspace = bounding box grown by M metres (default: min(20% of diagonal, range))");
  ws->excludes(margin);
  sub->add_option("--clearance", f->clearance, "Distance kept from every surface, metres");
  sub->add_option("--seed", f->seed, "Random seed");
  sub->add_option("--threads", f->threads, "Worker threads (0 = all)");
  sub->add_option("--max-guards", f->max_guards, "Stop after this many guards");
  sub->add_option("--time-limit", f->time_limit, "Stop guard selection after S seconds");
  sub->add_option("--guards", f->guards, "Guard method: randomized (default) or greedy")
      ->check(CLI::IsMember({"randomized", "greedy"}));
  sub->add_option("--sampling", f->sampling, "Candidate draws: rays (default) or rejection")
      ->check(CLI::IsMember({"rays", "rejection"}));
  sub->add_option("--pool", f->pool, "Greedy: approximate grid pool size");
  sub->add_flag("--no-prune", f->no_prune, "Keep redundant guards");
  sub->add_option("--start", f->start,
                  "Path start X,Y,Z (default: the guard nearest the bounding box's min corner)");
  sub->add_flag("--closed", f->closed, "Return to the start (closed tour)");
  sub->add_flag("--no-render", f->no_render, "Skip the PNG snapshots and report");
  sub->callback([&runner, f] { runner = [f] { return run_plan(*f); }; });
}

}  // namespace sightline::cli
