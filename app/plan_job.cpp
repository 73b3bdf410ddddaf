#include "app/plan_job.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <utility>

#include "app/cli_util.hpp"
#include "app/plan_folder.hpp"
#include "app/planar_plan_job.hpp"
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

  GuardProgressCallback progress;
  PlanOptions options = job.options;
  // Plain lines for logs: at most one per kLinePeriod seconds, so short runs print none.
  constexpr double kLinePeriod = 5.0;
  struct LineState {
    std::string stage = "load";
    GuardProgress last{0, 0.0, 0.0, 0.0};
    double printed = 0.0;
  };
  auto lines = std::make_shared<LineState>();
  auto print_line = [lines, t0] {
    const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (now - lines->printed < kLinePeriod) return;
    lines->printed = now;
    const GuardProgress& p = lines->last;
    std::fprintf(stderr, "progress: %s, %zu guards, coverage %.1f%% of reachable, %.1f s\n",
                 lines->stage.c_str(), p.guards,
                 p.reachable > 0 ? 100.0 * p.covered / p.reachable : 0.0, now);
    std::fflush(stderr);
  };
  if (job.show_progress) {
    progress = [](const GuardProgress& p) {
      std::fprintf(stderr, "\rguards %zu  coverage %.1f%% of reachable  %.2f s   ", p.guards,
                   p.reachable > 0 ? 100.0 * p.covered / p.reachable : 0.0,
                   p.elapsed_s);
    };
  } else if (job.progress_lines) {
    progress = [lines, print_line](const GuardProgress& p) {
      lines->last = p;
      print_line();
    };
    options.on_stage = [lines, print_line](const char* stage) {
      lines->stage = stage;
      print_line();
    };
  }
  Plan plan = plan_inspection(loaded.mesh, options, progress);
  if (job.show_progress) std::fprintf(stderr, "\n");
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
  out.render_ms = render_ms.value_or(0.0);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace sightline::app
