#include "render/run_pictures.hpp"

#include <chrono>
#include <cstdio>

#include "render/plan_report.hpp"
#include "render/render_error.hpp"
#include "render/report_html.hpp"
#include "render/viewer_scene.hpp"

namespace sightline::render {
namespace {

std::string viewer_note(const ViewerScene& s) {
  std::string note =
      "Surface coloured per patch as in the pictures: " + std::to_string(s.display_triangles) +
      " triangles shown";
  if (s.simplified) {
    char err[32];
    std::snprintf(err, sizeof err, "%.2g", 100.0 * s.simplify_error);
    note += ", simplified for display from " + std::to_string(s.coloured_triangles) +
            " (the mesh's " + std::to_string(s.source_triangles) +
            " split at patch colour boundaries; deviation about " + err + " % of the model's size)";
  } else if (s.coloured_triangles != s.source_triangles) {
    note +=
        " (the mesh's " + std::to_string(s.source_triangles) + " split at patch colour boundaries)";
  }
  return note + ". Numbers are the guards' tour order, as in the pictures.";
}

}  // namespace

std::optional<double> write_run_pictures(const Mesh& mesh, const Plan& plan,
                                         nlohmann::ordered_json& plan_json,
                                         const RunPictureOptions& options,
                                         const std::filesystem::path& outdir) {
  std::optional<double> ms;
  WrittenViews views;
  try {
    views = write_plan_views(mesh, plan, plan_title(plan_json), options.pictures, outdir);
    ms = views.render_ms;
    plan_json["timings_ms"]["render"] = views.render_ms;
  } catch (const RenderError& e) {
    if (!options.renderer_optional) throw;
    std::fprintf(stderr, "warning: no pictures drawn: %s\n", e.what());
  }
  Report report = plan_report(plan_json, views.views, views.files, options.outputs_prefix);
  if (options.pictures.report_viewer) {
    const auto t0 = std::chrono::steady_clock::now();
    ViewerSceneOptions vo;
    vo.colour_by = options.pictures.colour_by;
    const ViewerScene scene = viewer_scene(mesh, plan, vo);
    report.viewer = ReportViewer{scene.glb, viewer_note(scene)};
    plan_json["timings_ms"]["report_viewer"] =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  write_report_html(outdir / "report.html", report);
  return ms;
}

}  // namespace sightline::render
