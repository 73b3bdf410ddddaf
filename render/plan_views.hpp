#pragma once
// The pictures of one run: each requested view of a plan drawn with one renderer (the OSMesa
// context and compiled shaders are the slow part, so they are made once per run, not per view)
// and written as OUTDIR/view_<name>.png. The file names are fixed: other tools (the batch
// summary's thumbnails) link view_iso.png.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry/mesh.hpp"
#include "core/planner.hpp"
#include "render/camera.hpp"
#include "render/plan_picture.hpp"

namespace sightline::render {

struct PictureOptions {
  std::vector<View> views = {View::Iso, View::Top, View::Front, View::Side};
  int width = 1600;
  int height = 1200;
  ColourBy colour_by = ColourBy::Coverage;
  // report.html's interactive 3D view (--report-viewer on|off).
  bool report_viewer = true;
};

// "on" or "off"; anything else is ParameterError("report_viewer").
bool parse_report_viewer(std::string_view value);

// "iso,top,..." (duplicates dropped, order kept). ParameterError("views") when empty or a
// name is unknown.
std::vector<View> parse_views(std::string_view list);

// "WxH", both 1..16384. ParameterError("size") otherwise. (The driver may allow less; the
// renderer checks that when drawing.)
void parse_size(std::string_view text, int& width, int& height);

// "view_iso.png" etc.
std::string view_file_name(View view);

struct WrittenViews {
  std::vector<View> views;          // in the order drawn
  std::vector<std::string> files;   // names inside the output folder, same order
  double render_ms = 0.0;           // context, drawing, PNG encoding and writing
};

// Draws every view of options.views and writes the PNGs atomically into `outdir` (which must
// exist). Throws RenderError when no GL context can be had, InputError when a file cannot be
// written, ParameterError for a size the driver refuses.
WrittenViews write_plan_views(const Mesh& mesh, const Plan& plan, const std::string& title,
                              const PictureOptions& options, const std::filesystem::path& outdir);

}  // namespace sightline::render
