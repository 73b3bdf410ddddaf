#include "tools/plan_job.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/path_export.hpp"
#include "io/plan_json.hpp"
#include "tools/planar_plan_job.hpp"
#include "tools/run_pictures.hpp"

namespace sightline::cli {

std::string effective_config(const PlanJob& job, const Plan& plan) {
  const PlanOptions& o = job.options;
  std::ostringstream s;
  s.precision(17);
  s << "# Effective configuration of this plan; `sightline plan MESH --config THIS` repeats it.\n";
  if (std::isfinite(o.sensor.max_range)) s << "max_range = " << o.sensor.max_range << "\n";
  s << "min_range = " << o.sensor.min_range << "\n"
    << "max_incidence = " << o.sensor.max_incidence_deg << "\n"
    << "two_sided = " << (o.sensor.two_sided ? "true" : "false") << "\n"
    << "patch_size = " << plan.patches.patch_size << "\n"
    << "coverage = " << o.guards.coverage_target << "\n"
    << "candidates = " << o.guards.candidates << "\n"
    << "workspace = [" << plan.workspace.min.x() << ", " << plan.workspace.min.y() << ", "
    << plan.workspace.min.z() << ", " << plan.workspace.max.x() << ", " << plan.workspace.max.y()
    << ", " << plan.workspace.max.z() << "]\n"
    << "clearance = " << plan.clearance << "\n"
    << "seed = " << o.guards.seed << "\n"
    << "scale = " << job.load.scale << "\n"
    << "guards = \"" << (o.method == GuardMethod::Greedy ? "greedy" : "randomized") << "\"\n"
    << "sampling = \""
    << (o.guards.sampling == CandidateSampling::Rejection ? "rejection" : "rays") << "\"\n"
    << "start = [" << plan.start.x() << ", " << plan.start.y() << ", " << plan.start.z() << "]\n"
    << "closed = " << (o.closed ? "true" : "false") << "\n";
  if (const auto& cam = o.guards.camera) {
    // The FOV the camera file gave and the range its GSD allowed (max_range above) repeat it.
    s << "fov = [" << cam->fov_h_deg << ", " << cam->fov_v_deg << "]\n"
      << "pitch_range = [" << cam->pitch_min_deg << ", " << cam->pitch_max_deg << "]\n";
    if (cam->fixed_yaw_deg) s << "yaw = \"fixed:" << *cam->fixed_yaw_deg << "\"\n";
  }
  if (o.guards.max_guards != GuardOptions{}.max_guards) s << "max_guards = " << o.guards.max_guards << "\n";
  if (std::isfinite(o.guards.time_limit_s)) s << "time_limit = " << o.guards.time_limit_s << "\n";
  if (o.method == GuardMethod::Greedy) s << "pool = " << o.greedy_pool << "\n";
  if (o.guards.scoring == CandidateScoring::Exact) s << "scoring = \"exact\"\n";
  if (!o.guards.prune) s << "no_prune = true\n";
  if (!job.render) s << "no_render = true\n";
  const render::PictureOptions pictures_default;
  if (job.pictures.views != pictures_default.views) {
    s << "views = \"";
    for (std::size_t i = 0; i < job.pictures.views.size(); ++i) {
      s << (i ? "," : "") << render::view_name(job.pictures.views[i]);
    }
    s << "\"\n";
  }
  if (job.pictures.width != pictures_default.width || job.pictures.height != pictures_default.height) {
    s << "size = \"" << job.pictures.width << "x" << job.pictures.height << "\"\n";
  }
  if (job.pictures.colour_by == render::ColourBy::Count) s << "colour_by = \"count\"\n";
  return s.str();
}

PlanJobOutcome run_plan_job(const PlanJob& job) {
  if (io::is_planar_file(job.mesh)) return run_planar_plan_job(job);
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
  const Plan plan = plan_inspection(loaded.mesh, options, progress);
  if (job.show_progress) std::fprintf(stderr, "\n");
  for (const auto& w : plan.warnings) std::fprintf(stderr, "warning: %s: %s\n", job.mesh.c_str(), w.c_str());

  std::error_code ec;
  std::filesystem::create_directories(job.outdir, ec);
  if (ec) throw InputError(job.outdir.string(), "cannot create the output folder: " + ec.message());
  auto json =
      io::plan_to_json(loaded.mesh, plan, job.options, {job.mesh, job.load.scale, loaded.load_ms});
  io::write_file_atomically(job.outdir / "guards.csv", io::guards_to_csv(plan));
  io::write_file_atomically(job.outdir / "path.csv", io::path_to_csv(plan));
  io::write_file_atomically(job.outdir / "path.ply", io::path_to_ply(plan));
  io::write_file_atomically(job.outdir / "path.gltf", io::path_to_gltf(plan));
  io::write_file_atomically(job.outdir / "config.toml", effective_config(job, plan));
  // Pictures before plan.json, so plan.json still marks a finished job and records their time.
  const auto render_ms = job.render ? write_run_pictures(loaded.mesh, plan, json, {job.pictures, "", true},
                                                         job.outdir)
                                    : std::nullopt;
  io::write_file_atomically(job.outdir / "plan.json", io::json_text(json));

  PlanJobOutcome out;
  out.status = to_string(plan.guards.status);
  out.triangles = loaded.mesh.triangle_count();
  out.surface_area = loaded.mesh.surface_area;
  out.coverage = plan.guards.fraction();
  out.coverage_of_reachable = plan.guards.fraction_of_reachable();
  out.guards = plan.guards.guards.size();
  out.unreachable_guards = plan.unreachable_guards.size();
  out.path_length = plan.path_length;
  out.render_ms = render_ms.value_or(0.0);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace sightline::cli
