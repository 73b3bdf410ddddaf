// `sightline plan MESH -o OUTDIR`: the main job. Loads, plans guards, writes plan.json,
// guards.csv and the effective configuration into OUTDIR (each file atomically).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/mission_flags.hpp"
#include "app/plan_flags.hpp"
#include "app/plan_job.hpp"
#include "core/error.hpp"
#include "core/planner.hpp"
#include "io/planar_file.hpp"
#include "tools/commands.hpp"

namespace sightline::cli {
namespace {

struct PlanCommandFlags {
  std::string mesh;
  std::string outdir;
  PlanFlags plan;
  std::optional<std::string> export_formats;  // --export qgc,kml: mission files too
  MissionFlags mission;
};

int run_plan(const PlanCommandFlags& c) {
  const PlanFlags& f = c.plan;
  PlanJob job = make_plan_job(f, c.mesh, io::input_kind(c.mesh));
  job.outdir = c.outdir;
  // Mission flags too, so a bad --origin is reported before planning, not after.
  std::vector<io::MissionFormat> formats;
  io::MissionOptions mission;
  if (c.export_formats) {
    formats = io::parse_mission_formats(*c.export_formats, "export");
    mission = c.mission.options();
  } else if (c.mission.origin) {
    throw ParameterError("origin", "applies with {export} only");
  }
  const PlanJobOutcome r = run_plan_job(job);
  if (job.options.guards.camera) {
    std::cout << "camera: " << describe(*job.options.guards.camera, job.options.sensor) << "\n";
  }
  if (job.sector) std::cout << "camera: " << describe(*job.sector) << "\n";
  std::cout << "status: " << r.status << "\n"
            << "guards: " << r.guards << "\n"
            << "coverage: " << r.coverage << " of the surface, " << r.coverage_of_reachable
            << " of the reachable surface\n";
  if (r.audit_samples > 0) {
    char audit[160];
    std::snprintf(audit, sizeof audit,
                  "audit: %.4f +/- %.4f of the surface (%zu independent points)\n",
                  r.audit_coverage, r.audit_standard_error, r.audit_samples);
    std::cout << audit;
  }
  std::cout << "path length: " << r.path_length << " m"
            << (r.unreachable_guards
                    ? ", " + std::to_string(r.unreachable_guards) + " guards unreachable"
                    : "")
            << "\n"
            << "plan: " << (job.outdir / "plan.json").string() << "\n";
  if (job.render) {
    std::cout << "report: " << (job.outdir / "report.html").string() << " (render " << r.render_ms
              << " ms)\n";
  }
  if (c.export_formats)
    print_export_summary(export_mission(job.outdir / "plan.json", job.outdir, formats, mission,
                                        c.mission.footprint, c.mission.allow_below_origin));
  return kExitOk;
}

}  // namespace

void register_plan(CLI::App& app, CommandRunner& runner) {
  auto f = std::make_shared<PlanCommandFlags>();
  CLI::App* sub = app.add_subcommand("plan", "Plan guards (and the inspection path) for a mesh");
  // A flag given twice (config file, then command line) keeps its last value.
  sub->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  sub->add_option("mesh", f->mesh,
                  "Mesh file (any format assimp reads) or floor plan (.geojson, .wkt)")
      ->required();
  sub->add_option("-o,--output", f->outdir, "Output folder")->required();
  add_plan_flags(*sub, f->plan);
  sub->add_option("--export", f->export_formats,
                  "Also write mission files into the output folder: qgc, wpl, kml, csv "
                  "(comma-separated; needs --origin; see `sightline export`)");
  f->mission.add_to(*sub);
  sub->callback([&runner, f] { runner = [f] { return run_plan(*f); }; });
}

}  // namespace sightline::cli
