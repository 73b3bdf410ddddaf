#include "app/plan_job.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <utility>

#include "app/cli_util.hpp"
#include "app/plan_folder.hpp"
#include "app/planar_plan_job.hpp"
#include "app/progress_printer.hpp"
#include "core/error.hpp"

namespace sightline::app {

PlanJob make_plan_job(const PlanFlags& f, std::string input, io::InputKind kind) {
  PlanJob job;
  job.mesh = std::move(input);
  job.kind = kind;
  job.settings = f;
  const bool planar = kind == io::InputKind::FloorPlan;
  job.options = to_plan_options(f, planar);
  if (planar) job.sector = f.camera.sector();
  job.load = f.mesh_flags.load_options();
  job.render = !f.no_render;
  job.exterior = f.exterior;
  if (f.exterior && !planar) {
    throw ParameterError("exterior",
                         "applies to planar files (GeoJSON, WKT) only; a mesh "
                         "is always inspected from outside");
  }
  job.pictures.views = render::parse_views(f.views);
  render::parse_size(f.size, job.pictures.width, job.pictures.height);
  job.pictures.colour_by = render::parse_colour_by(f.colour_by);
  job.pictures.report_viewer = render::parse_report_viewer(f.report_viewer);
  job.show_progress = !f.quiet && stderr_is_terminal();
  job.progress_lines = !f.quiet && !stderr_is_terminal();
  return job;
}

PlanJobOutcome run_plan_job(const PlanJob& job) {
  if (job.kind == io::InputKind::FloorPlan) return run_planar_plan_job(job);
  const auto t0 = std::chrono::steady_clock::now();
  job.options.validate();
  const io::LoadedMesh loaded = io::load_mesh(job.mesh, job.load);
  for (const auto& w : loaded.warnings) std::fprintf(stderr, "warning: %s: %s\n", job.mesh.c_str(), w.c_str());

  PlanOptions options = job.options;
  using Mode = ProgressPrinter::Mode;
  const Mode mode = job.show_progress    ? Mode::Terminal
                    : job.progress_lines ? Mode::Lines
                                         : Mode::Off;
  auto printer = std::make_shared<ProgressPrinter>(mode);
  GuardProgressCallback progress;
  if (mode != Mode::Off) {
    progress = [printer](const GuardProgress& p) {
      char what[96];
      std::snprintf(what, sizeof what, "%zu guards, coverage %.1f%% of reachable", p.guards,
                    p.reachable > 0 ? 100.0 * p.covered / p.reachable : 0.0);
      printer->update(what);
    };
  }
  if (mode == Mode::Lines)
    options.on_stage = [printer](const char* stage) { printer->stage(stage); };
  Plan plan = plan_inspection(loaded.mesh, options, progress);
  printer->finish();
  // Core names settings as {key}; this job is the command line's, which spells them as flags.
  for (auto& w : plan.warnings) w = spell_plan_settings(w, flag_of);
  for (const auto& w : plan.warnings) std::fprintf(stderr, "warning: %s: %s\n", job.mesh.c_str(), w.c_str());
  // A file that lost faces in reading says so in plan.json too, not only on stderr (above).
  const auto loss = io::face_loss_warnings(loaded.faces);
  plan.warnings.insert(plan.warnings.begin(), loss.begin(), loss.end());

  const PlanFolderOptions folder{job.mesh,         loaded.scale,        loaded.load_ms,
                                 job.render,       job.pictures,        loaded.up,
                                 loaded.up_source, loaded.scale_source, job.settings};
  const auto render_ms =
      write_plan_folder(loaded.mesh, plan, job.options, folder, job.outdir);

  PlanJobOutcome out;
  out.status = to_string(plan.guards.status);
  out.triangles = loaded.mesh.triangle_count();
  out.surface_area = loaded.mesh.surface_area;
  out.coverage = plan.guards.rule_fraction();
  out.coverage_of_reachable = plan.guards.rule_fraction_of_reachable();
  out.guards = plan.guards.guards.size();
  out.unreachable_guards = plan.unreachable_guards.size();
  out.path_length = plan.path_length;
  out.audit_samples = plan.audit.samples;
  out.audit_coverage = plan.audit.views_counted ? plan.audit.views_coverage : plan.audit.coverage;
  out.audit_standard_error =
      plan.audit.views_counted ? plan.audit.views_standard_error : plan.audit.standard_error;
  out.render_ms = render_ms.value_or(0.0);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace sightline::app
