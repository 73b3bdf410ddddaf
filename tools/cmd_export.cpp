// `sightline export PLAN.json -o DIR --origin LAT,LON,ALT [--format qgc,wpl,kml,csv]`: the plan
// as flyable mission files (docs/missions.md).
#include <memory>

#include "app/mission_flags.hpp"
#include "tools/commands.hpp"

namespace sightline::cli {
namespace {

struct ExportCommandFlags {
  std::string plan;
  std::string outdir;
  std::string formats = "qgc,wpl,kml,csv";
  MissionFlags mission;
};

int run_export(const ExportCommandFlags& f) {
  const auto formats = io::parse_mission_formats(f.formats, "format");
  const io::MissionOptions options = f.mission.options();
  print_export_summary(export_mission(f.plan, f.outdir, formats, options, f.mission.footprint,
                                      f.mission.allow_below_origin));
  return kExitOk;
}

}  // namespace

void register_export(CLI::App& app, CommandRunner& runner) {
  auto f = std::make_shared<ExportCommandFlags>();
  CLI::App* sub = app.add_subcommand(
      "export", "Write a plan as a flyable mission: QGroundControl .plan, MAVLink .waypoints, KML, CSV");
  sub->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  sub->add_option("plan", f->plan, "plan.json written by `sightline plan`")->required();
  sub->add_option("-o,--output", f->outdir, "Output folder")->required();
  sub->add_option("--format", f->formats, "Comma-separated: qgc, wpl, kml, csv (default all)");
  f->mission.add_to(*sub);
  sub->callback([&runner, f] { runner = [f] { return run_export(*f); }; });
}

}  // namespace sightline::cli
