#pragma once
// The settings of `sightline plan` (shared with `sightline batch` and the Python module's
// plan()): one table (app/setting.hpp) gives the flags, the TOML keys, the Python keywords, the
// range checks and what config.toml records. A new setting is one row in plan_flags.cpp (or in
// the sensor, camera or mesh rows) plus the line of to_plan_options (or the stage) that reads it.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "app/camera_flags.hpp"
#include "app/cli_util.hpp"
#include "app/sensor_flags.hpp"
#include "app/setting.hpp"
#include "core/planner.hpp"
#include "io/planar_file.hpp"

namespace sightline::app {

// The values of the plan settings as given (defaults otherwise).
struct PlanFlags {
  std::string config;
  SensorFlags sensor;
  CameraFlags camera;
  MeshFlags mesh_flags;
  double coverage = 0.99;
  std::size_t candidates = GuardOptions{}.candidates;
  std::optional<std::string> workspace;
  std::optional<double> margin;
  std::optional<double> clearance;
  std::optional<double> min_altitude;
  double voxel_size = 0.0;
  double free_space_memory_mb = ReachableOptions::kDefaultMemoryBudget / 1e6;
  std::optional<std::size_t> max_voxels;  // deprecated: an error naming its replacement
  bool enter_enclosed = false;
  bool quiet = false;
  std::uint64_t seed = 1;
  std::size_t threads = 0;
  std::optional<std::size_t> max_guards;
  std::optional<double> time_limit;
  std::string guards = "randomized";
  std::string sampling = "rays";
  std::string scoring = "estimate";
  std::size_t pool = 20'000;
  bool no_prune = false;
  bool resolve = false;
  std::size_t resolve_per_round = ResolveOptions{}.per_round;
  std::size_t resolve_pool = 0;
  bool no_merge = false;
  bool no_guard_bound = false;
  std::optional<double> guard_bound_time;
  std::size_t audit_points = ReportOptions::kDefaultAuditSamples;
  std::size_t views_per_point = 1;
  std::string triangulation_angle = "10,45";
  bool no_render = false;
  std::string views = "iso,top,front,side";
  std::string size = "1600x1200";
  std::string colour_by = "coverage";
  std::string report_viewer = "on";
  std::optional<std::string> start;
  bool closed = false;
  bool exterior = false;

  // The table, in the order of `sightline plan --help`.
  static const std::vector<Setting<PlanFlags>>& settings();
};

// Which plan flags a command registers. `batch` has its own per-file --time-limit (a wall-clock
// budget that also bounds guard selection), so it leaves plan's out.
struct PlanFlagSet {
  bool time_limit = true;
};

// The registered plan options, so a command can forward what the user gave to a `plan` child.
struct PlanFlagOptions {
  std::vector<CLI::Option*> options;

  // "--name=value" (or "--name" for a given flag) for every option given on the command line or
  // through --config, last value winning; --config itself is left out (already expanded).
  std::vector<std::string> given_arguments() const;
  // The registered option with long name `name` (without dashes), or nullptr.
  CLI::Option* find(const std::string& name) const;
};

// A core text (a warning, an error) with each `{key}` that names a plan setting (a row of
// PlanFlags::settings(), the sensor, camera and mesh rows included) written as spell(key). Any
// other `{...}` stays as written: core puts file and object names into its texts, and those may
// hold braces.
std::string spell_plan_settings(const std::string& text,
                                const std::function<std::string(const std::string&)>& spell);

// Registers the plan flags on `sub` (with the last-value-wins policy --config relies on).
PlanFlagOptions add_plan_flags(CLI::App& sub, PlanFlags& f, PlanFlagSet set = {});

// Validated planner options; throws ParameterError naming the setting. For a floor plan
// (`planar`) the camera flags are left to CameraFlags::sector().
PlanOptions to_plan_options(const PlanFlags& f, bool planar = false);

// config.toml's settings: `key = value` for every row whose rule for `kind` records it, in
// table order. `used` holds the values the plan used (what it resolved filled in).
std::string recorded_settings(const PlanFlags& used, io::InputKind kind);

// "1.5,2,3": numbers as config.toml and the flags write them (17 significant digits).
std::string numbers_text(std::initializer_list<double> values);

}  // namespace sightline::app
