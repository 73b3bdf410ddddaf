#include "app/plan_flags.hpp"

#include "core/error.hpp"

namespace sightline::app {

PlanFlagOptions add_plan_flags(CLI::App& sub, PlanFlags& f, PlanFlagSet set) {
  // A flag given twice (config file, then command line) keeps its last value.
  sub.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  // Everything registered from here on is a plan flag; the options added before are the
  // command's own (positional inputs, -o).
  const std::size_t before = sub.get_options().size();
  sub.add_option("--config", f.config,
                 "TOML file of flag values (keys: flag names, '_' for '-'); flags given on the "
                 "command line win");
  f.sensor.add_to(sub);
  f.camera.add_to(sub, true);
  f.mesh_flags.add_to(sub);
  sub.add_option("--coverage", f.coverage, "Coverage target, fraction of reachable area");
  sub.add_option("--candidates", f.candidates, "Candidates scored per round (k)");
  auto* ws = sub.add_option("--workspace", f.workspace, "xmin,ymin,zmin,xmax,ymax,zmax");
  auto* margin = sub.add_option(
      "--margin", f.margin,
      "Workspace = bounding box grown by M metres (default: min(20% of diagonal, range))");
  ws->excludes(margin);
  sub.add_option("--clearance", f.clearance,
                 "Distance kept from every surface by guards and path, metres (default: a "
                 "quarter of the patch size; 0 allowed)");
  sub.add_option("--min-altitude", f.min_altitude,
                 "No guard, roadmap node or path point below z = H metres (the plan frame, z "
                 "up; with --origin z = 0 is the origin's altitude): the workspace's floor is "
                 "raised to H");
  sub.add_option("--voxel-size", f.voxel_size,
                 "Reachable free-space voxel side near surfaces, metres (default: half "
                 "the clearance; openings wider than 2 clearance + 2 dip + 1.73 voxels pass)");
  sub.add_option("--free-space-memory", f.free_space_memory_mb,
                 "Memory budget of the sparse free space, MB (default 4000); a grid above it is "
                 "an error, never coarsened");
  sub.add_option("--max-voxels", f.max_voxels, "Deprecated (free space is sparse): an error");
  sub.add_flag("--enter-enclosed", f.enter_enclosed,
               "A robot from outside may enter space the surface encloses (winding number > "
               "0.5) through gaps wider than it; default: such space is blocked");
  sub.add_flag("--quiet", f.quiet, "No progress lines on stderr");
  sub.add_option("--seed", f.seed, "Random seed");
  sub.add_option("--threads", f.threads, "Worker threads (0 = all)");
  sub.add_option("--max-guards", f.max_guards, "Stop after this many guards");
  if (set.time_limit) {
    sub.add_option("--time-limit", f.time_limit,
                   "Bound the whole plan (free space, guards, path) to S seconds; out of time it "
                   "ends with status time_limit");
  }
  sub.add_option("--guards", f.guards, "Guard method: randomized (default) or greedy")
      ->check(CLI::IsMember({"randomized", "greedy"}));
  sub.add_option("--sampling", f.sampling, "Candidate draws: rays (default) or rejection")
      ->check(CLI::IsMember({"rays", "rejection"}));
  sub.add_option("--scoring", f.scoring,
                 "Candidate scores: estimate (sampled, the winner verified; default) or exact")
      ->check(CLI::IsMember({"estimate", "exact"}));
  sub.add_option("--pool", f.pool, "Greedy: approximate grid pool size");
  sub.add_flag("--no-prune", f.no_prune, "Keep redundant guards");
  sub.add_flag("--resolve", f.resolve,
               "Randomized, no camera: re-solve the cover over the runners-up the loop scored "
               "(greedy + redundancy elimination); the loop's guards stay if it finds no fewer");
  sub.add_option("--resolve-per-round", f.resolve_per_round,
                 "Runners-up kept per round for --resolve")
      ->check(CLI::PositiveNumber);
  sub.add_option("--resolve-pool", f.resolve_pool,
                 "Viewpoints drawn after the loop and added to the re-solve's pool (turns "
                 "--resolve on): more finds fewer guards, at the cost of their visible sets");
  sub.add_flag(
      "--no-merge", f.no_merge,
      "Randomized, no camera: keep the loop's guards (no pair merge; no guard dropped into "
      "the coverage above the target)");
  sub.add_flag("--no-guard-bound", f.no_guard_bound,
               "Skip the lower bounds on the guard count (any-placement bounds and pool LP)");
  sub.add_option("--guard-bound-time", f.guard_bound_time,
                 "Seconds the fractional witness bound may spend on its rounds (a shorter "
                 "budget gives a weaker, still valid bound; default: 15% of the plan's time)")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--audit-points", f.audit_points,
                 "Surface samples of the plan's own coverage audit (plan.json audit; 0 = none)");
  sub.add_option("--start", f.start,
                 "Path start X,Y,Z; only space reachable from it is inspected (default: from "
                 "outside, the free workspace-boundary point nearest the model's min corner)");
  sub.add_flag("--closed", f.closed, "Return to the start (closed tour)");
  sub.add_flag("--exterior", f.exterior,
               "Planar files: inspect the shapes' outside, inside an enclosing rectangle "
               "--margin metres beyond them (default: a fifth of their diagonal)");
  sub.add_flag("--no-render", f.no_render, "Skip the PNG snapshots and report");
  sub.add_option("--views", f.views, "Snapshots to draw, comma-separated: iso,top,front,side");
  sub.add_option("--size", f.size, "Snapshot size WxH in pixels (default 1600x1200)");
  sub.add_option("--colour-by", f.colour_by,
                 "Surface colours: coverage (seen / not seen / unreachable) or count (guards "
                 "seeing it)");

  PlanFlagOptions out;
  const auto all = sub.get_options();
  out.options.assign(all.begin() + static_cast<std::ptrdiff_t>(before), all.end());
  return out;
}

std::vector<std::string> PlanFlagOptions::given_arguments() const {
  std::vector<std::string> args;
  for (CLI::Option* o : options) {
    if (o->count() == 0 || o->get_lnames().empty()) continue;
    const std::string name = o->get_lnames().front();
    if (name == "config") continue;
    if (o->get_expected_max() == 0) {
      if (o->as<bool>()) args.push_back("--" + name);
    } else {
      // `=` keeps values that start with '-' (negative coordinates) attached to their flag.
      args.push_back("--" + name + "=" + o->as<std::string>());
    }
  }
  return args;
}

CLI::Option* PlanFlagOptions::find(const std::string& name) const {
  for (CLI::Option* o : options) {
    for (const auto& l : o->get_lnames()) {
      if (l == name) return o;
    }
  }
  return nullptr;
}

PlanOptions to_plan_options(const PlanFlags& f, bool planar) {
  PlanOptions o;
  o.sensor = f.sensor.constraints();
  if (!planar) o.guards.camera = f.camera.model(o.sensor);
  o.guards.coverage_target = f.coverage;
  o.guards.candidates = f.candidates;
  o.guards.seed = f.seed;
  if (f.max_guards) o.guards.max_guards = *f.max_guards;
  if (f.time_limit) o.guards.time_limit_s = *f.time_limit;
  o.guards.sampling =
      f.sampling == "rejection" ? CandidateSampling::Rejection : CandidateSampling::RayShooting;
  o.guards.scoring = f.scoring == "exact" ? CandidateScoring::Exact : CandidateScoring::Estimate;
  o.guards.prune = !f.no_prune;
  o.guards.resolve = f.resolve;
  o.guards.resolve_per_round = f.resolve_per_round;
  o.guards.resolve_pool = f.resolve_pool;
  o.guards.merge = !f.no_merge;
  o.guard_bound = !f.no_guard_bound;
  if (f.guard_bound_time) o.guard_bound_time_s = *f.guard_bound_time;
  o.audit_samples = f.audit_points;
  o.method = f.guards == "greedy" ? GuardMethod::Greedy : GuardMethod::Randomized;
  o.greedy_pool = f.pool;
  // PlanOptions reads 0 as "default"; a 0 the user typed is a mistake, not a request for it.
  if (f.sensor.patch_size && !(*f.sensor.patch_size > 0.0)) {
    throw ParameterError("--patch-size", "must be a positive number of metres");
  }
  o.patch_size = f.sensor.patch_size.value_or(0.0);
  if (f.workspace) o.workspace = parse_box(*f.workspace, "--workspace");
  o.margin = f.margin.value_or(-1.0);
  o.clearance = f.clearance.value_or(-1.0);
  if (f.clearance && !(*f.clearance >= 0.0)) {
    throw ParameterError("--clearance", "must be a finite number >= 0");
  }
  o.min_altitude = f.min_altitude;
  o.voxel_size = f.voxel_size;
  if (f.max_voxels) {
    throw ParameterError("--max-voxels",
                         "is gone: free space is sparse and never coarsened; "
                         "its budget is --free-space-memory (MB)");
  }
  if (!(f.free_space_memory_mb >= 1.0) || !std::isfinite(f.free_space_memory_mb)) {
    throw ParameterError("--free-space-memory", "must be at least 1 MB");
  }
  o.free_space_memory = static_cast<std::size_t>(f.free_space_memory_mb * 1e6);
  o.enter_enclosed = f.enter_enclosed;
  o.threads = f.threads;
  if (f.start) o.start = parse_vec3(*f.start, "--start");
  o.closed = f.closed;
  o.validate();
  return o;
}

}  // namespace sightline::app
