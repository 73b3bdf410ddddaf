#include "app/plan_flags.hpp"

#include <algorithm>
#include <sstream>

#include "core/error.hpp"

namespace sightline::app {
namespace {

using P = PlanFlags;

bool greedy(const PlanFlags& f) {
  return f.guards == "greedy";
}
bool resolving(const PlanFlags& f) {
  return f.resolve;
}
bool multiview(const PlanFlags& f) {
  return f.views_per_point >= 2;
}

// Counts that size a buffer get an upper bound, so that a typo is refused by name instead of
// failing on memory.
constexpr double kMaxCount = 1e8;

// The rows of `plan` after the sensor, camera and mesh ones, in `sightline plan --help` order.
std::vector<Setting<P>> own_settings() {
  return {
      {.key = "coverage",
       .slot = member(&P::coverage),
       .help = "Coverage target, fraction of reachable area",
       .range = between(0.0, 1.0, true),
       .mesh = Record::Always,
       .floor = Record::Always},
      {.key = "candidates",
       .slot = member(&P::candidates),
       .help = "Candidates scored per round (k)",
       .range = between(1, 1e6),
       .mesh = Record::Always,
       .floor = Record::Always},
      {.key = "workspace",
       .slot = member(&P::workspace),
       .help = "xmin,ymin,zmin,xmax,ymax,zmax",
       .numbers = true,
       .excludes = "margin",
       .mesh = Record::Always},
      {.key = "margin",
       .slot = member(&P::margin),
       .help = "Workspace = bounding box grown by M metres (default: min(20% of diagonal, range))",
       .floor = Record::WhenSet},
      {.key = "clearance",
       .slot = member(&P::clearance),
       .help = "Distance kept from every surface by guards and path, metres (default: a quarter "
               "of the patch size; 0 allowed)",
       .range = at_least(0.0),
       .mesh = Record::Always,
       .floor = Record::Always},
      {.key = "min_altitude",
       .slot = member(&P::min_altitude),
       .help = "No guard, roadmap node or path point below z = H metres (the plan frame, z up; "
               "with --origin z = 0 is the origin's altitude): the workspace's floor is raised "
               "to H",
       .mesh = Record::WhenSet},
      {.key = "voxel_size",
       .slot = member(&P::voxel_size),
       .help = "Reachable free-space voxel side near surfaces, metres (default: half the "
               "clearance; openings wider than 2 clearance + 2 dip + 1.73 voxels pass)",
       .range = at_least(0.0),
       .mesh = Record::WhenChanged},
      {.key = "free_space_memory",
       .slot = member(&P::free_space_memory_mb),
       .help = "Memory budget of the sparse free space, MB (default 4000); a grid above it is "
               "an error, never coarsened",
       .range = at_least(1.0),
       .mesh = Record::WhenChanged},
      {.key = "max_voxels",
       .slot = member(&P::max_voxels),
       .help = "Gone (free space is sparse, never coarsened): an error naming "
               "--free-space-memory",
       .range = at_least(1)},
      {.key = "enter_enclosed",
       .slot = member(&P::enter_enclosed),
       .help = "A robot from outside may enter space the surface encloses (winding number > "
               "0.5) through gaps wider than it; default: such space is blocked",
       .mesh = Record::WhenChanged},
      {.key = "quiet", .slot = member(&P::quiet), .help = "No progress lines on stderr"},
      {.key = "seed",
       .slot = member(&P::seed),
       .help = "Random seed",
       .range = at_least(0),
       .mesh = Record::Always,
       .floor = Record::Always},
      {.key = "threads",
       .slot = member(&P::threads),
       .help = "Worker threads (0 = all)",
       .range = between(0, 4096)},
      {.key = "max_guards",
       .slot = member(&P::max_guards),
       .help = "Stop after this many guards",
       .range = at_least(1),
       .mesh = Record::WhenSet,
       .floor = Record::WhenSet},
      {.key = "time_limit",
       .slot = member(&P::time_limit),
       .help = "Bound the whole plan (free space, guards, path) to S seconds; out of time it "
               "ends with status time_limit",
       .range = between(0.0, SettingRange::kInf, true),
       .mesh = Record::WhenSet,
       .floor = Record::WhenSet},
      {.key = "guards",
       .slot = member(&P::guards),
       .help = "Guard method: randomized (default) or greedy",
       .choices = {"randomized", "greedy"},
       .mesh = Record::Always},
      {.key = "sampling",
       .slot = member(&P::sampling),
       .help = "Candidate draws: rays (default) or rejection",
       .choices = {"rays", "rejection"},
       .mesh = Record::Always},
      {.key = "scoring",
       .slot = member(&P::scoring),
       .help = "Candidate scores: estimate (sampled, the winner verified; default) or exact",
       .choices = {"estimate", "exact"},
       .mesh = Record::WhenChanged},
      {.key = "pool",
       .slot = member(&P::pool),
       .help = "Greedy: approximate grid pool size",
       .range = between(1, kMaxCount),
       .mesh = Record::Always,
       .record_if = greedy},
      {.key = "no_prune",
       .slot = member(&P::no_prune),
       .help = "Keep redundant guards",
       .mesh = Record::WhenChanged,
       .floor = Record::WhenChanged},
      {.key = "resolve",
       .slot = member(&P::resolve),
       .help = "Randomized, no camera: re-solve the cover over the runners-up the loop scored "
               "(greedy + redundancy elimination); the loop's guards stay if it finds no fewer",
       .mesh = Record::WhenChanged},
      {.key = "resolve_per_round",
       .slot = member(&P::resolve_per_round),
       .help = "Runners-up kept per round for --resolve",
       .range = between(1, kMaxCount),
       .mesh = Record::WhenChanged,
       .record_if = resolving},
      {.key = "resolve_pool",
       .slot = member(&P::resolve_pool),
       .help = "Viewpoints drawn after the loop and added to the re-solve's pool (turns "
               "--resolve on): more finds fewer guards, at the cost of their visible sets",
       .range = between(0, kMaxCount),
       .mesh = Record::WhenChanged},
      {.key = "no_merge",
       .slot = member(&P::no_merge),
       .help = "Randomized, no camera: keep the loop's guards (no pair merge; no guard dropped "
               "into the coverage above the target)",
       .mesh = Record::WhenChanged},
      {.key = "no_guard_bound",
       .slot = member(&P::no_guard_bound),
       .help = "Skip the lower bounds on the guard count (any-placement bounds and pool LP)",
       .mesh = Record::WhenChanged},
      {.key = "guard_bound_time",
       .slot = member(&P::guard_bound_time),
       .help = "Wall-clock cap in seconds on the fractional witness bound (a binding cap gives "
               "a weaker, still valid bound that depends on the machine; default: none, its "
               "budget is counted work, the same on every machine)",
       .range = at_least(0.0),
       .mesh = Record::WhenSet},
      {.key = "audit_points",
       .slot = member(&P::audit_points),
       .help = "Surface samples of the plan's own coverage audit (plan.json audit; 0 = none)",
       .range = between(0, kMaxCount),
       .mesh = Record::WhenChanged},
      {.key = "views_per_point",
       .slot = member(&P::views_per_point),
       .help = "Photogrammetry coverage: a point counts as covered when K guards see it (every "
               "single-view constraint) and, K >= 2, two of them subtend an angle within "
               "--triangulation-angle at it (default 1: single coverage)",
       .range = between(1, 1e6),
       .mesh = Record::WhenChanged},
      {.key = "triangulation_angle",
       .slot = member(&P::triangulation_angle),
       .help = "LO,HI degrees: the pair's angle at the point, used when --views-per-point >= 2 "
               "(default 10,45)",
       .numbers = true,
       .mesh = Record::Always,
       .record_if = multiview},
      {.key = "start",
       .slot = member(&P::start),
       .help = "Path start X,Y,Z; only space reachable from it is inspected (default: from "
               "outside, the free workspace-boundary point nearest the model's min corner)",
       .numbers = true,
       .mesh = Record::Always,
       .floor = Record::Always},
      {.key = "closed",
       .slot = member(&P::closed),
       .help = "Return to the start (closed tour)",
       .mesh = Record::Always,
       .floor = Record::Always},
      {.key = "exterior",
       .slot = member(&P::exterior),
       .help = "Planar files: inspect the shapes' outside, inside an enclosing rectangle "
               "--margin metres beyond them (default: a fifth of their diagonal)",
       .floor = Record::Always},
      {.key = "no_render",
       .slot = member(&P::no_render),
       .help = "Skip the PNG snapshots and report",
       .mesh = Record::WhenChanged,
       .floor = Record::WhenChanged},
      {.key = "views",
       .slot = member(&P::views),
       .help = "Snapshots to draw, comma-separated: iso,top,front,side",
       .mesh = Record::WhenChanged},
      {.key = "size",
       .slot = member(&P::size),
       .help = "Snapshot size WxH in pixels (default 1600x1200)",
       .mesh = Record::WhenChanged},
      {.key = "colour_by",
       .slot = member(&P::colour_by),
       .help = "Surface colours: coverage (seen / not seen / unreachable) or count (guards "
               "seeing it)",
       .mesh = Record::WhenChanged},
      {.key = "report_viewer",
       .slot = member(&P::report_viewer),
       .help = "report.html's interactive 3D view (three.js and the scene inlined): on or off",
       .choices = {"on", "off"},
       .mesh = Record::WhenChanged},
  };
}

}  // namespace

const std::vector<Setting<PlanFlags>>& PlanFlags::settings() {
  static const std::vector<Setting<P>> rows = [] {
    std::vector<Setting<P>> all;
    all.push_back({.key = "config",
                   .slot = member(&P::config),
                   .help = "TOML file of flag values (keys: flag names, '_' for '-'); flags "
                           "given on the command line win"});
    for (auto& r : nested(SensorFlags::settings(), &P::sensor)) all.push_back(std::move(r));
    for (auto& r : nested(CameraFlags::settings(true), &P::camera)) all.push_back(std::move(r));
    for (auto& r : nested(MeshFlags::settings(), &P::mesh_flags)) all.push_back(std::move(r));
    for (auto& r : own_settings()) all.push_back(std::move(r));
    return all;
  }();
  return rows;
}

PlanFlagOptions add_plan_flags(CLI::App& sub, PlanFlags& f, PlanFlagSet set) {
  // A flag given twice (config file, then command line) keeps its last value.
  sub.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  std::vector<Setting<P>> rows;
  for (const auto& r : PlanFlags::settings()) {
    if (r.key == "time_limit" && !set.time_limit) continue;
    rows.push_back(r);
  }
  return {add_settings(sub, rows, f)};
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
  o.seed = f.seed;
  if (f.max_guards) o.guards.max_guards = *f.max_guards;
  if (f.time_limit) o.stop.time_limit_s = *f.time_limit;
  o.guards.sampling =
      f.sampling == "rejection" ? CandidateSampling::Rejection : CandidateSampling::RayShooting;
  o.guards.scoring = f.scoring == "exact" ? CandidateScoring::Exact : CandidateScoring::Estimate;
  o.improve.prune = !f.no_prune;
  o.improve.resolve = f.resolve;
  o.improve.resolve_per_round = f.resolve_per_round;
  o.improve.resolve_pool = f.resolve_pool;
  o.improve.merge = !f.no_merge;
  o.report.guard_bound = !f.no_guard_bound;
  if (f.guard_bound_time) o.report.guard_bound_time_s = *f.guard_bound_time;
  o.report.audit_samples = f.audit_points;
  o.guards.views.views = f.views_per_point;
  const auto angles = parse_numbers(f.triangulation_angle, 2, "triangulation_angle");
  o.guards.views.angle_lo_deg = angles[0];
  o.guards.views.angle_hi_deg = angles[1];
  o.selector.method = f.guards == "greedy" ? GuardMethod::Greedy : GuardMethod::Randomized;
  o.selector.greedy_pool = f.pool;
  // PlanOptions reads 0 as "default"; a 0 the user typed is a mistake, not a request for it.
  if (f.sensor.patch_size && !(*f.sensor.patch_size > 0.0)) {
    throw ParameterError("patch_size", "must be a positive number of metres");
  }
  o.patches.patch_size = f.sensor.patch_size.value_or(0.0);
  if (f.workspace) o.free_space.workspace = parse_box(*f.workspace, "workspace");
  o.free_space.margin = f.margin.value_or(-1.0);
  o.free_space.clearance = f.clearance.value_or(-1.0);
  if (f.clearance && !(*f.clearance >= 0.0)) {
    throw ParameterError("clearance", "must be a finite number >= 0");
  }
  o.free_space.min_altitude = f.min_altitude;
  o.free_space.voxel_size = f.voxel_size;
  if (f.max_voxels) {
    throw ParameterError("max_voxels",
                         "is gone: free space is sparse and never coarsened; "
                         "its budget is {free_space_memory} (MB)");
  }
  o.free_space.memory_budget = static_cast<std::size_t>(f.free_space_memory_mb * 1e6);
  o.free_space.enter_enclosed = f.enter_enclosed;
  o.threads = f.threads;
  if (f.start) o.route.start = parse_vec3(*f.start, "start");
  o.route.closed = f.closed;
  o.validate();
  return o;
}

std::string recorded_settings(const PlanFlags& used, io::InputKind kind) {
  const PlanFlags defaults;
  std::string out;
  for (const auto& r : PlanFlags::settings()) {
    const Record rule = kind == io::InputKind::Mesh ? r.mesh : r.floor;
    const SettingSlot value = slot_of(r, used);
    if (!recorded(rule, value, slot_of(r, defaults))) continue;
    if (r.record_if && !r.record_if(used)) continue;
    out += toml_line(r.key, value, r.numbers);
  }
  return out;
}

std::string numbers_text(std::initializer_list<double> values) {
  std::ostringstream s;
  s.precision(17);
  const char* sep = "";
  for (double v : values) {
    s << sep << v;
    sep = ",";
  }
  return s.str();
}

std::string spell_plan_settings(const std::string& text,
                                const std::function<std::string(const std::string&)>& spell) {
  const auto& rows = PlanFlags::settings();
  return spell_keys(text, [&](const std::string& key) {
    const bool setting = std::any_of(rows.begin(), rows.end(),
                                     [&](const Setting<PlanFlags>& r) { return r.key == key; });
    return setting ? spell(key) : "{" + key + "}";
  });
}

}  // namespace sightline::app
