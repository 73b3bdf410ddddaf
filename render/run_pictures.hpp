#pragma once
// The pictures and report of one run: view_<name>.png for each requested view and report.html,
// written into a folder. One call shared by `sightline plan` (through the plan job) and
// `sightline render`.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/geometry/mesh.hpp"
#include "core/planner.hpp"
#include "render/plan_views.hpp"

namespace sightline::render {

struct RunPictureOptions {
  PictureOptions pictures;
  // Where the plan's other outputs are, relative to `outdir` ("" = the same folder).
  std::string outputs_prefix;
  // true: a missing OpenGL driver is a warning (the plan is still useful); false: an error.
  bool renderer_optional = true;
};

// Draws the views, records their time as timings_ms.render in `plan_json` (so the caller can
// write it into plan.json afterwards) and writes report.html from it, with the 3D view unless
// options.pictures.report_viewer is off (its time as timings_ms.report_viewer). Returns the
// rendering time in ms, or nullopt when the renderer was unavailable and optional.
std::optional<double> write_run_pictures(const Mesh& mesh, const Plan& plan,
                                         nlohmann::ordered_json& plan_json,
                                         const RunPictureOptions& options,
                                         const std::filesystem::path& outdir);

}  // namespace sightline::render
