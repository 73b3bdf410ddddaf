#include "app/plan_folder.hpp"

#include <cmath>
#include <iostream>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/path_export.hpp"
#include "io/plan_json.hpp"
#include "io/staged_folder.hpp"
#include "render/run_pictures.hpp"

namespace sightline::app {

io::PlanSource plan_source(const PlanFolderOptions& folder) {
  return {folder.mesh, folder.scale,     folder.load_ms,
          folder.up,   folder.up_source, folder.scale_source};
}

std::string effective_config(const PlanOptions& o, const Plan& plan,
                             const PlanFolderOptions& folder) {
  PlanFlags used = folder.settings;
  used.sensor.max_range =
      std::isfinite(o.sensor.max_range) ? std::optional(o.sensor.max_range) : std::nullopt;
  used.sensor.patch_size = plan.patches.patch_size;
  const Aabb& ws = plan.workspace;
  used.workspace =
      numbers_text({ws.min.x(), ws.min.y(), ws.min.z(), ws.max.x(), ws.max.y(), ws.max.z()});
  used.clearance = plan.clearance;
  used.mesh_flags.scale = folder.scale;
  used.mesh_flags.up = to_string(folder.up);
  used.start = numbers_text({plan.start.x(), plan.start.y(), plan.start.z()});
  // The FOV the camera file gave and the range its GSD allowed (max_range above) repeat it.
  used.camera.fov.reset();
  used.camera.pitch_range.reset();
  used.camera.yaw = "free";
  if (const auto& cam = o.guards.camera) {
    used.camera.fov = numbers_text({cam->fov_h_deg, cam->fov_v_deg});
    used.camera.pitch_range = numbers_text({cam->pitch_min_deg, cam->pitch_max_deg});
    if (cam->fixed_yaw_deg) used.camera.yaw = "fixed:" + numbers_text({*cam->fixed_yaw_deg});
  }
  used.max_guards = o.guards.max_guards != GuardOptions{}.max_guards
                        ? std::optional(o.guards.max_guards)
                        : std::nullopt;
  used.time_limit =
      std::isfinite(o.stop.time_limit_s) ? std::optional(o.stop.time_limit_s) : std::nullopt;
  used.no_render = !folder.render;
  used.views.clear();
  for (std::size_t i = 0; i < folder.pictures.views.size(); ++i) {
    used.views += (i ? "," : "") + render::view_name(folder.pictures.views[i]);
  }
  used.size = std::to_string(folder.pictures.width) + "x" + std::to_string(folder.pictures.height);
  used.colour_by = folder.pictures.colour_by == render::ColourBy::Count ? "count" : "coverage";
  used.report_viewer = folder.pictures.report_viewer ? "on" : "off";
  return "# Effective configuration of this plan; `sightline plan MESH --config THIS` repeats "
         "it.\n" +
         recorded_settings(used, io::InputKind::Mesh);
}

std::optional<double> write_plan_folder(const Mesh& mesh, const Plan& plan,
                                        const PlanOptions& options, const PlanFolderOptions& folder,
                                        const std::filesystem::path& outdir) {
  // Written beside the folder and moved in when complete: a failure leaves it as it was, and
  // an earlier run's files the new one does not write (pictures, missions) are removed.
  io::StagedFolder stage(outdir);
  report_removed_staging(stage);
  const std::filesystem::path& d = stage.dir();
  auto json = io::plan_to_json(mesh, plan, options, plan_source(folder));
  io::write_file_atomically(d / "guards.csv", io::guards_to_csv(plan));
  io::write_file_atomically(d / "path.csv", io::path_to_csv(plan));
  io::write_file_atomically(d / "path.ply", io::path_to_ply(plan));
  io::write_file_atomically(d / "path.gltf", io::path_to_gltf(plan));
  io::write_file_atomically(d / "config.toml", effective_config(options, plan, folder));
  // Pictures before plan.json, so plan.json still marks a finished folder and records their time.
  const auto render_ms =
      folder.render ? render::write_run_pictures(mesh, plan, json, {folder.pictures, "", true}, d)
                    : std::nullopt;
  io::write_file_atomically(d / "plan.json", io::json_text(json));
  report_removed(stage.commit(io::is_plan_folder_file, "plan.json"));
  return render_ms;
}

void report_removed(const std::vector<std::filesystem::path>& removed) {
  for (const auto& p : removed) std::cerr << "removed stale: " << p.string() << "\n";
}

void report_removed_staging(const io::StagedFolder& stage) {
  for (const auto& p : stage.removed_stale_staging())
    std::cerr << "removed stale: " << p.string()
              << " (the staging folder of a run that ended before finishing)\n";
}

}  // namespace sightline::app
