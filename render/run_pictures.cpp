#include "render/run_pictures.hpp"

#include <cstdio>

#include "render/render_error.hpp"
#include "render/report_html.hpp"
#include "render/plan_report.hpp"

namespace sightline::render {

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
  write_report_html(outdir / "report.html",
                    plan_report(plan_json, views.views, views.files, options.outputs_prefix));
  return ms;
}

}  // namespace sightline::render
