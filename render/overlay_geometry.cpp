#include "render/overlay_geometry.hpp"

#include <cmath>

#include "core/math.hpp"

namespace sightline::render {

OverlayVertex overlay_vertex(double x, double y, double z, const Rgb& colour) {
  OverlayVertex v;
  v.x = static_cast<float>(x);
  v.y = static_cast<float>(y);
  v.z = static_cast<float>(z);
  v.rgba[0] = colour[0];
  v.rgba[1] = colour[1];
  v.rgba[2] = colour[2];
  v.rgba[3] = 255;
  return v;
}

void add_disc(OverlayTriangles& out, double x, double y, double z, double radius,
              const Rgb& colour, int segments) {
  if (segments < 3) segments = 3;
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2.0 * kPi * i / segments, a1 = 2.0 * kPi * (i + 1) / segments;
    out.push_back(overlay_vertex(x, y, z, colour));
    out.push_back(overlay_vertex(x + radius * std::cos(a0), y + radius * std::sin(a0), z, colour));
    out.push_back(overlay_vertex(x + radius * std::cos(a1), y + radius * std::sin(a1), z, colour));
  }
}

void add_rect(OverlayTriangles& out, double x0, double y0, double x1, double y1, double z,
              const Rgb& colour) {
  const OverlayVertex a = overlay_vertex(x0, y0, z, colour), b = overlay_vertex(x1, y0, z, colour),
                      c = overlay_vertex(x1, y1, z, colour), d = overlay_vertex(x0, y1, z, colour);
  out.insert(out.end(), {a, b, c, a, c, d});
}

void add_thick_polyline(OverlayTriangles& out, const std::vector<ScreenPoint>& points,
                        const std::vector<Rgb>& colours, double width) {
  if (points.size() < 2 || colours.size() != points.size() || !(width > 0)) return;
  const double h = 0.5 * width;
  // Joins are discs a little coarser than markers: at line widths of a few pixels 12 segments
  // are indistinguishable from a circle.
  const int join_segments = h > 6 ? 20 : 12;
  // Direction of the last drawn segment, to decide where a join is needed.
  double prev_dx = 0, prev_dy = 0;
  bool have_prev = false;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const ScreenPoint& p = points[i];
    const ScreenPoint& q = points[i + 1];
    const double dx = q.x - p.x, dy = q.y - p.y;
    const double len = std::hypot(dx, dy);
    if (!(len > 1e-9)) continue;
    const double ux = dx / len, uy = dy / len;
    // A round join only where the line turns visibly: on a gentle bend the wedge left open
    // between two quads is narrower than h * angle, well under a pixel below ~0.15 rad at the
    // widths used. Dense smooth paths then cost one quad per point instead of a disc each.
    if (!have_prev) {
      add_disc(out, p.x, p.y, p.depth, h, colours[i], join_segments);  // start cap
    } else if (prev_dx * ux + prev_dy * uy < std::cos(std::min(0.15, 0.5 / h))) {
      add_disc(out, p.x, p.y, p.depth, h, colours[i], join_segments);
    }
    prev_dx = ux;
    prev_dy = uy;
    have_prev = true;
    const double nx = -uy * h, ny = ux * h;
    const OverlayVertex a = overlay_vertex(p.x + nx, p.y + ny, p.depth, colours[i]);
    const OverlayVertex b = overlay_vertex(p.x - nx, p.y - ny, p.depth, colours[i]);
    const OverlayVertex c = overlay_vertex(q.x - nx, q.y - ny, q.depth, colours[i + 1]);
    const OverlayVertex d = overlay_vertex(q.x + nx, q.y + ny, q.depth, colours[i + 1]);
    out.insert(out.end(), {a, b, c, a, c, d});
  }
  if (have_prev) {
    const ScreenPoint& e = points.back();
    add_disc(out, e.x, e.y, e.depth, h, colours.back(), join_segments);  // end cap
  }
}

}  // namespace sightline::render
