#include "app/plan_folder.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/path_export.hpp"
#include "io/plan_json.hpp"
#include "render/run_pictures.hpp"

namespace sightline::app {

io::PlanSource plan_source(const PlanFolderOptions& folder) {
  return {folder.mesh, folder.scale,     folder.load_ms,
          folder.up,   folder.up_source, folder.scale_source};
}

std::string effective_config(const PlanOptions& o, const Plan& plan,
                             const PlanFolderOptions& folder) {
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
    << "scale = " << folder.scale << "\n"
    << "up = \"" << to_string(folder.up) << "\"\n"
    << "guards = \"" << (o.method == GuardMethod::Greedy ? "greedy" : "randomized") << "\"\n"
    << "sampling = \"" << (o.guards.sampling == CandidateSampling::Rejection ? "rejection" : "rays")
    << "\"\n"
    << "start = [" << plan.start.x() << ", " << plan.start.y() << ", " << plan.start.z() << "]\n"
    << "closed = " << (o.closed ? "true" : "false") << "\n";
  if (const auto& cam = o.guards.camera) {
    // The FOV the camera file gave and the range its GSD allowed (max_range above) repeat it.
    s << "fov = [" << cam->fov_h_deg << ", " << cam->fov_v_deg << "]\n"
      << "pitch_range = [" << cam->pitch_min_deg << ", " << cam->pitch_max_deg << "]\n";
    if (cam->fixed_yaw_deg) s << "yaw = \"fixed:" << *cam->fixed_yaw_deg << "\"\n";
  }
  if (o.guards.max_guards != GuardOptions{}.max_guards)
    s << "max_guards = " << o.guards.max_guards << "\n";
  if (std::isfinite(o.guards.time_limit_s)) s << "time_limit = " << o.guards.time_limit_s << "\n";
  if (o.method == GuardMethod::Greedy) s << "pool = " << o.greedy_pool << "\n";
  if (o.guards.scoring == CandidateScoring::Exact) s << "scoring = \"exact\"\n";
  if (!o.guards.prune) s << "no_prune = true\n";
  if (o.guards.resolve) {
    s << "resolve = true\n";
    if (o.guards.resolve_per_round != GuardOptions{}.resolve_per_round)
      s << "resolve_per_round = " << o.guards.resolve_per_round << "\n";
  }
  if (o.guards.resolve_pool > 0) s << "resolve_pool = " << o.guards.resolve_pool << "\n";
  if (!o.guards.merge) s << "no_merge = true\n";
  if (!o.guard_bound) s << "no_guard_bound = true\n";
  if (o.guard_bound_time_s >= 0.0) s << "guard_bound_time = " << o.guard_bound_time_s << "\n";
  if (o.audit_samples != PlanOptions::kDefaultAuditSamples)
    s << "audit_points = " << o.audit_samples << "\n";
  if (o.min_altitude) s << "min_altitude = " << *o.min_altitude << "\n";
  if (o.voxel_size > 0) s << "voxel_size = " << o.voxel_size << "\n";
  if (o.free_space_memory != PlanOptions{}.free_space_memory)
    s << "free_space_memory = " << static_cast<double>(o.free_space_memory) / 1e6 << "\n";
  if (!folder.render) s << "no_render = true\n";
  const render::PictureOptions pictures_default;
  if (folder.pictures.views != pictures_default.views) {
    s << "views = \"";
    for (std::size_t i = 0; i < folder.pictures.views.size(); ++i) {
      s << (i ? "," : "") << render::view_name(folder.pictures.views[i]);
    }
    s << "\"\n";
  }
  if (folder.pictures.width != pictures_default.width ||
      folder.pictures.height != pictures_default.height) {
    s << "size = \"" << folder.pictures.width << "x" << folder.pictures.height << "\"\n";
  }
  if (folder.pictures.colour_by == render::ColourBy::Count) s << "colour_by = \"count\"\n";
  return s.str();
}

std::optional<double> write_plan_folder(const Mesh& mesh, const Plan& plan,
                                        const PlanOptions& options, const PlanFolderOptions& folder,
                                        const std::filesystem::path& outdir) {
  std::error_code ec;
  std::filesystem::create_directories(outdir, ec);
  if (ec) throw InputError(outdir.string(), "cannot create the output folder: " + ec.message());
  auto json = io::plan_to_json(mesh, plan, options, plan_source(folder));
  io::write_file_atomically(outdir / "guards.csv", io::guards_to_csv(plan));
  io::write_file_atomically(outdir / "path.csv", io::path_to_csv(plan));
  io::write_file_atomically(outdir / "path.ply", io::path_to_ply(plan));
  io::write_file_atomically(outdir / "path.gltf", io::path_to_gltf(plan));
  io::write_file_atomically(outdir / "config.toml", effective_config(options, plan, folder));
  // Pictures before plan.json, so plan.json still marks a finished folder and records their time.
  const auto render_ms =
      folder.render ? render::write_run_pictures(mesh, plan, json, {folder.pictures, "", true}, outdir)
                    : std::nullopt;
  io::write_file_atomically(outdir / "plan.json", io::json_text(json));
  return render_ms;
}

}  // namespace sightline::app
