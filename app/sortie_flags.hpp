#pragma once
// Battery limits on `sightline export` and `plan --export` (--max-flight-time, --reserve,
// --max-waypoints, --home) and the export of a tour split into sorties (docs/missions.md,
// "Sorties").
#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/mission.hpp"
#include "io/mission_formats.hpp"
#include "io/plan_reader.hpp"

namespace sightline::app {

struct ExportOutcome;

struct SortieFlags {
  std::optional<double> max_flight_time_min;
  double reserve = SortieLimits{}.reserve;
  std::optional<std::size_t> max_waypoints;
  std::optional<std::string> home;  // "X,Y,Z" in the plan frame

  void add_to(CLI::App& sub);
  // Sets o.limits and o.home_local; throws ParameterError naming the setting.
  void apply(io::MissionOptions& o) const;
};

// Writes the sorties of `plan` (options.limits must limit something) into outdir: one tour that
// fits keeps the single mission's names; a split writes mission_NN.* per format, mission.kml
// with a folder per sortie and mission.csv with a sortie column when those formats are asked
// for, and sorties.json in both cases. Stale files of the other layout are removed.
ExportOutcome export_sorties(const io::StoredPlan& plan, const std::filesystem::path& plan_file,
                             const std::filesystem::path& outdir,
                             const std::vector<io::MissionFormat>& formats,
                             const io::MissionOptions& options,
                             const std::vector<io::GeoPoint>& footprint);

}  // namespace sightline::app
