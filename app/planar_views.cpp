#include "app/planar_views.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/camera/camera_model.hpp"
#include "io/atomic_file.hpp"
#include "render/offscreen_renderer.hpp"
#include "render/planar_walls.hpp"
#include "render/png_writer.hpp"
#include "render/render_scene.hpp"

namespace sightline::app {
namespace {

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

}  // namespace

void write_planar_views(const std::filesystem::path& outdir, const PlanarScene& scene,
                        const PlanarPlan& plan, const Plan& lifted, const PlanarViewText& text) {
  const PlanarWorkspace& ws = scene.workspace();
  std::vector<render::CoverageState> states(plan.pieces.count(), render::CoverageState::NotSeen);
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (plan.guards.covered[i]) states[i] = render::CoverageState::Seen;
    else if (plan.guards.unreachable[i]) states[i] = render::CoverageState::Unreachable;
  }
  const double width = render::default_wall_width(ws);
  const render::PlanarWalls walls = render::planar_walls(ws, plan.pieces, states, width);

  render::RenderScene rs;
  rs.mesh = &walls.mesh;
  rs.triangle_colours = walls.colours;
  // Markers and path sit a band's depth above the walls' plane, so where the path turns at a
  // reflex corner (touching a band's edge) it is drawn in front, never "behind the surface".
  const Vec3 up(0, 0, width);
  for (const auto& p : lifted.path) rs.path.push_back(p + up);
  const auto& guards = lifted.guards.guards;
  if (!lifted.tour.empty()) {
    for (auto id : lifted.tour) rs.guards.push_back(guards[id].position + up);
  } else {
    for (const auto& g : guards) rs.guards.push_back(g.position + up);
  }
  if (!lifted.path.empty()) rs.start = lifted.start + up;
  if (plan.sector) {
    // Each guard's sector as apex, arc, apex, as deep as a 3D guard's frustum marker.
    const double depth = frustum_marker_length(text.max_range, ws.bounds().diagonal());
    const double half = plan.sector->half_rad();
    const int steps = std::max(2, static_cast<int>(std::ceil(plan.sector->fov_deg / 10.0)));
    for (const PlanarGuard& g : plan.guards.guards) {
      const Vec3 apex(g.position.x(), g.position.y(), 0.0);
      std::vector<Vec3> line{apex + up};
      for (int k = 0; k <= steps; ++k) {
        const double a = deg_to_rad(g.heading_deg) - half + 2.0 * half * k / steps;
        line.push_back(apex + up + depth * Vec3(std::cos(a), std::sin(a), 0.0));
      }
      line.push_back(apex + up);
      rs.view_outlines.push_back(std::move(line));
    }
  }
  rs.legend = render::coverage_legend();
  if (text.exterior) rs.legend.push_back({render::kNeutralGrey, "enclosing rectangle"});
  const std::string range =
      std::isfinite(text.max_range) ? format("range %.3g m", text.max_range) : "no range limit";
  rs.caption.push_back(text.file + " (" + (text.exterior ? "exterior" : "interior") + "), " +
                       format("incidence <= %.3g deg, ", text.max_incidence_deg) + range +
                       (plan.sector ? format(", sector %.4g deg", plan.sector->fov_deg) : ""));
  rs.caption.push_back(
      std::to_string(guards.size()) + " guards, " +
      format("coverage %.1f%% of the walls (%.1f%% of reachable), path %.2f m",
             100.0 * plan.guards.fraction(), 100.0 * plan.guards.fraction_of_reachable(),
             plan.path_length) +
      (plan.unreachable_guards.empty()
           ? std::string()
           : ", " + std::to_string(plan.unreachable_guards.size()) + " guards unreachable"));

  render::OffscreenRenderer renderer;
  render::RenderOptions ro;  // 1600 x 1200
  ro.view = render::View::Top;
  const std::string png = render::encode_png(renderer.render(rs, ro).image);
  io::write_file_atomically(outdir / "view_top.png", png);
  io::write_file_atomically(outdir / "view_iso.png", png);
}

}  // namespace sightline::app
