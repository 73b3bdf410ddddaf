#include "render/plan_views.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>

#include "core/error.hpp"
#include "render/iso_direction.hpp"
#include "render/offscreen_renderer.hpp"
#include "render/png_writer.hpp"

namespace sightline::render {

std::vector<View> parse_views(std::string_view list) {
  std::vector<View> out;
  std::size_t pos = 0;
  while (pos <= list.size()) {
    const std::size_t comma = std::min(list.find(',', pos), list.size());
    const std::string_view name = list.substr(pos, comma - pos);
    View v{};
    try {
      v = parse_view(name);
    } catch (const ParameterError&) {
      throw ParameterError("views",
                           "'" + std::string(name) + "' is not one of iso, top, front, side");
    }
    if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
    pos = comma + 1;
  }
  return out;
}

void parse_size(std::string_view text, int& width, int& height) {
  const auto fail = [&] {
    return ParameterError("size",
                          "'" + std::string(text) + "' is not WxH with both sides 1..16384 pixels");
  };
  const std::size_t x = text.find('x');
  if (x == std::string_view::npos) throw fail();
  int w = 0, h = 0;
  const char* b = text.data();
  const auto rw = std::from_chars(b, b + x, w);
  const auto rh = std::from_chars(b + x + 1, b + text.size(), h);
  if (rw.ec != std::errc{} || rw.ptr != b + x || rh.ec != std::errc{} ||
      rh.ptr != b + text.size() || w < 1 || h < 1 || w > 16384 || h > 16384) {
    throw fail();
  }
  width = w;
  height = h;
}

bool parse_report_viewer(std::string_view value) {
  if (value == "on") return true;
  if (value == "off") return false;
  throw ParameterError("report_viewer", "'" + std::string(value) + "' is not one of on, off");
}

std::string view_file_name(View view) { return "view_" + view_name(view) + ".png"; }

WrittenViews write_plan_views(const Mesh& mesh, const Plan& plan, const std::string& title,
                              const PictureOptions& options, const std::filesystem::path& outdir) {
  const auto t0 = std::chrono::steady_clock::now();
  WrittenViews out;
  OffscreenRenderer renderer;  // one context for every view
  RenderOptions ro;
  ro.width = options.width;
  ro.height = options.height;
  if (options.views.empty()) return out;
  ro.iso_forward = widest_iso_forward(mesh);  // not edge-on
  // One scene for all views; only the caption's first line names the view.
  PlanPicture picture(mesh, plan, title, options.colour_by, view_name(options.views.front()));
  RenderScene& scene = picture.scene;
  for (const View v : options.views) {
    ro.view = v;
    scene.caption.front() = caption_title(mesh, title, view_name(v));
    const RenderResult r = renderer.render(scene, ro);
    write_png(outdir / view_file_name(v), r.image);
    out.views.push_back(v);
    out.files.push_back(view_file_name(v));
  }
  out.render_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace sightline::render
