#pragma once
// The mission flags shared by `sightline export` and `sightline plan --export`, and the one
// function both call to turn a plan.json into mission files.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/mission.hpp"
#include "io/mission_formats.hpp"
#include "app/sortie_flags.hpp"

namespace sightline::app {

struct MissionFlags {
  std::optional<std::string> origin;  // "LAT,LON,ALT"
  double speed = io::MissionOptions{}.speed;
  std::optional<double> takeoff_alt;
  double hold = io::MissionOptions{}.hold_s;
  std::string heading_mode = "guard";
  std::string end = "rtl";
  std::string firmware = "px4";
  std::string gimbal_pitch = "-90,30";
  bool footprint = false;  // KML: the model's outline (loads the plan's mesh)
  SortieFlags sorties;     // --max-flight-time, --reserve, --max-waypoints, --home
  bool allow_below_origin = false;  // write missions with waypoints below the origin's altitude

  // --origin, --speed, --takeoff-alt, --hold, --heading-mode, --end, --firmware, --gimbal-pitch,
  // --footprint, --allow-below-origin
  void add_to(CLI::App& sub);
  // Validated options; throws ParameterError naming the setting (--origin when it is missing).
  io::MissionOptions options() const;
};

struct ExportOutcome {
  std::vector<std::filesystem::path> files;
  std::size_t waypoints = 0;
  std::size_t guards = 0;
  std::size_t guards_without_view = 0;
  std::size_t below_home = 0;  // waypoints lower than the origin
  // With battery limits (tools/sortie_flags): the split, one line per sortie.
  bool split = false;
  double total_s = 0.0, longest_s = 0.0;
  std::string sortie_summary;
  std::vector<std::string> sortie_lines;
};

// Reads `plan_file`, builds the mission and writes each format into `outdir` atomically.
// footprint: the KML also outlines the model (its mesh is loaded again, as `render` does).
// Throws InputError(plan_file), writing nothing, when a waypoint would fly below the origin's
// altitude, unless allow_below_origin; the reason names the lowest waypoint.
ExportOutcome export_mission(const std::filesystem::path& plan_file,
                             const std::filesystem::path& outdir,
                             const std::vector<io::MissionFormat>& formats,
                             const io::MissionOptions& options, bool footprint = false,
                             bool allow_below_origin = false);

// The summary lines both commands print.
void print_export_summary(const ExportOutcome& r);

}  // namespace sightline::app
