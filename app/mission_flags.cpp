#include "app/mission_flags.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "app/cli_util.hpp"
#include "app/locate_mesh.hpp"
#include "app/plan_folder.hpp"
#include "app/setting.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/mesh_loader.hpp"
#include "io/plan_reader.hpp"
#include "io/staged_folder.hpp"

namespace sightline::app {

void MissionFlags::add_to(CLI::App& sub) {
  sub.add_option("--origin", origin,
                 "LAT,LON,ALT: WGS84 degrees and metres above mean sea level of the model "
                 "frame's origin (x east, y north, z up)");
  // Limits no inspection flight reaches, so that a typo is refused by name (docs/missions.md).
  check_option(sub.add_option("--speed", speed, "Flight speed, m/s (default 3; at most 100)"),
               "speed", false, between(0.0, 100.0, true));
  check_option(sub.add_option("--takeoff-alt", takeoff_alt,
                              "Takeoff altitude above home, metres (default: the path start's, at "
                              "least 2; at most 10000)"),
               "takeoff_alt", false, between(0.0, 10000.0));
  check_option(sub.add_option("--hold", hold,
                              "Seconds held at each guard before its photo (default 1; at most "
                              "3600)"),
               "hold", false, between(0.0, 3600.0));
  sub.add_option("--heading-mode", heading_mode,
                 "guard: the vehicle turns to each guard's view (default); path: it faces along "
                 "the path and the gimbal yaws")
      ->check(CLI::IsMember({"guard", "path"}));
  sub.add_option("--end", end, "After the last waypoint: rtl (return to launch, default) or land")
      ->check(CLI::IsMember({"rtl", "land"}));
  sub.add_option("--firmware", firmware, "Autopilot recorded in the .plan: px4 (default) or ardupilot")
      ->check(CLI::IsMember({"px4", "ardupilot"}));
  sub.add_option("--gimbal-pitch", gimbal_pitch,
                 "MIN,MAX gimbal pitch in degrees (default -90,30; a camera plan's limits win)");
  sub.add_flag("--footprint", footprint,
               "KML: outline the model (the convex hull of its mesh, loaded again)");
  sorties.add_to(sub);
  sub.add_flag("--allow-below-origin", allow_below_origin,
               "Write the mission even when waypoints are below the origin's altitude (default: "
               "an error naming the lowest)");
}

io::MissionOptions MissionFlags::options() const {
  if (!origin) throw ParameterError("origin", "is required: LAT,LON,ALT of the model origin");
  io::MissionOptions o;
  const auto g = parse_numbers(*origin, 3, "origin");
  o.origin = {g[0], g[1], g[2]};
  o.speed = speed;
  o.takeoff_alt = takeoff_alt.value_or(-1.0);
  if (takeoff_alt && *takeoff_alt < 0.0) throw ParameterError("takeoff_alt", "must be >= 0 metres");
  o.hold_s = hold;
  o.heading = heading_mode == "path" ? io::HeadingMode::Path : io::HeadingMode::Guard;
  o.end = end == "land" ? io::MissionEnd::Land : io::MissionEnd::ReturnToLaunch;
  o.firmware = firmware == "ardupilot" ? io::Firmware::ArduPilot : io::Firmware::Px4;
  const auto p = parse_numbers(gimbal_pitch, 2, "gimbal_pitch");
  o.pitch_min_deg = p[0];
  o.pitch_max_deg = p[1];
  sorties.apply(o);
  o.validate();
  return o;
}

namespace {

// A waypoint below the origin's altitude flies into the ground when the origin is on it: the
// model lying on its side (wrong up axis) or a path under the model's base.
void refuse_below_origin(const io::Mission& m, const std::filesystem::path& plan_file) {
  std::size_t below = 0;
  std::size_t lowest = 0;
  for (std::size_t i = 0; i < m.waypoints.size(); ++i) {
    if (m.waypoints[i].rel_alt < 0.0) ++below;
    if (m.waypoints[i].rel_alt < m.waypoints[lowest].rel_alt) lowest = i;
  }
  if (below == 0) return;
  const io::MissionWaypoint& w = m.waypoints[lowest];
  char where[160];
  std::snprintf(where, sizeof where, "waypoint %zu (path point %zu at %.3f, %.3f, %.3f)", lowest,
                w.path_index, w.local.x(), w.local.y(), w.local.z());
  char depth[32];
  std::snprintf(depth, sizeof depth, "%.2f", -w.rel_alt);
  throw InputError(plan_file.string(),
                   std::to_string(below) + " of " + std::to_string(m.waypoints.size()) +
                       " waypoints are below the origin's altitude; the lowest, " + where +
                       ", is " + depth +
                       " m below it. Plan again with --min-altitude H to keep the flight above "
                       "z = H, or with --up if the model lies on its side (plan.json input.up); "
                       "--allow-below-origin writes the mission anyway");
}

}  // namespace

ExportOutcome export_mission(const std::filesystem::path& plan_file,
                             const std::filesystem::path& outdir,
                             const std::vector<io::MissionFormat>& formats,
                             const io::MissionOptions& options, bool footprint,
                             bool allow_below_origin) {
  const io::StoredPlan plan = io::read_plan(plan_file);
  io::Mission m = io::build_mission(plan, plan_file.string(), options);
  if (!allow_below_origin) refuse_below_origin(m, plan_file);
  const bool kml = std::find(formats.begin(), formats.end(), io::MissionFormat::Kml) != formats.end();
  if (footprint && kml) {
    if (plan.json.value("planar", false)) {
      std::cerr << "warning: --footprint: a floor plan has no mesh to outline; skipped\n";
    } else {
      const io::LoadOptions load = io::load_options(plan);
      const io::LoadedMesh loaded = io::load_mesh(locate_mesh(plan.mesh, plan_file), load);
      io::add_footprint(m, loaded.mesh);
    }
  }
  if (options.limits.limited())
    return export_sorties(plan, plan_file, outdir, formats, options, m.footprint);
  // Every format or none: written beside the folder, moved in when all are (io/staged_folder).
  io::StagedFolder stage(outdir);
  report_removed_staging(stage);
  ExportOutcome r;
  for (const auto f : formats) {
    io::write_file_atomically(stage.dir() / io::mission_file_name(f), io::mission_text(m, f));
    r.files.push_back(stage.target() / io::mission_file_name(f));
  }
  report_removed(stage.commit(io::is_mission_file));
  r.waypoints = m.waypoints.size();
  for (const auto& w : m.waypoints) {
    r.guards += w.guard >= 0;
    r.below_home += w.rel_alt < 0.0;
  }
  r.guards_without_view = m.guards_without_view;
  return r;
}

void print_export_summary(const ExportOutcome& r) {
  std::cout << "mission: " << r.waypoints << " waypoints, " << r.guards << " photos\n";
  if (r.guards_without_view) {
    std::cerr << "warning: " << r.guards_without_view
              << " guards have no view direction in the plan (no camera, no new_area_centroid); "
                 "they face along the path with the gimbal level\n";
  }
  if (r.below_home) {
    std::cerr << "warning: " << r.below_home
              << " waypoints are below the origin's altitude (z < 0): check that the model's "
                 "ground is at z = 0 and --origin's altitude is the ground's\n";
  }
  if (!r.sortie_summary.empty()) std::cout << "sorties: " << r.sortie_summary << "\n";
  for (const auto& line : r.sortie_lines) std::cout << "  " << line << "\n";
  for (const auto& f : r.files) std::cout << "wrote: " << f.string() << "\n";
}

}  // namespace sightline::app
