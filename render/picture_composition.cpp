#include "render/picture_composition.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "render/palette.hpp"
#include "render/text_geometry.hpp"

namespace sightline::render {
namespace {

constexpr Rgb kCaptionBand = {36, 40, 48};
constexpr Rgb kCaptionText = {236, 238, 242};
constexpr Rgb kPanel = {255, 255, 255};
constexpr Rgb kPanelBorder = {190, 195, 202};
constexpr Rgb kInk = {30, 32, 36};
constexpr Rgb kLabelBox = {30, 32, 36};
constexpr Rgb kLabelText = {255, 255, 255};
constexpr float kOnTopDepth = -0.999f;  // inside the clip volume's near face

// Mixes `c` towards `towards` by fraction f.
Rgb mix(const Rgb& c, const Rgb& towards, double f) {
  Rgb out{};
  for (int i = 0; i < 3; ++i) {
    out[i] = static_cast<std::uint8_t>(std::lround((1.0 - f) * c[i] + f * towards[i]));
  }
  return out;
}

double caption_line_height(double u) { return kTextLineHeight * u * 1.1; }
double caption_padding(double u) { return 6.0 * u; }

void add_legend(OverlayTriangles& out, const RenderScene& scene, const PictureLayout& layout) {
  struct Row {
    Rgb colour;
    std::string label;
    bool gradient;
  };
  std::vector<Row> rows;
  for (const auto& e : scene.legend) rows.push_back({e.colour, e.label, false});
  if (scene.path.size() >= 2) rows.push_back({path_colour(0.0), "path (start to end)", true});
  if (!scene.guards.empty()) rows.push_back({kGuardColour, "guard (tour order)", false});
  if (scene.start) rows.push_back({kStartColour, "start", false});
  if (rows.empty()) return;

  const double u = layout.ui_scale;
  const double pad = 5.0 * u, row_h = kTextLineHeight * u, swatch = 8.0 * u;
  const double gradient_w = 3.0 * swatch;
  double label_w = 0.0;
  for (const auto& r : rows) label_w = std::max(label_w, text_width(r.label, u));
  const double x0 = layout.model_frame.x + pad, y0 = layout.model_frame.y + pad;
  const double x1 = x0 + 2 * pad + gradient_w + pad + label_w;
  const double y1 = y0 + 2 * pad + row_h * static_cast<double>(rows.size()) - (row_h - swatch);
  const double border = std::max(1.0, 0.5 * u);
  add_rect(out, x0 - border, y0 - border, x1 + border, y1 + border, kOnTopDepth, kPanelBorder);
  add_rect(out, x0, y0, x1, y1, kOnTopDepth, kPanel);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double ry = y0 + pad + row_h * static_cast<double>(i);
    const double sx = x0 + pad;
    if (rows[i].gradient) {
      const int steps = 24;
      for (int k = 0; k < steps; ++k) {
        add_rect(out, sx + gradient_w * k / steps, ry, sx + gradient_w * (k + 1) / steps,
                 ry + swatch, kOnTopDepth, path_colour((k + 0.5) / steps));
      }
    } else {
      add_rect(out, sx + gradient_w - swatch - border, ry - border, sx + gradient_w + border,
               ry + swatch + border, kOnTopDepth, kInk);
      add_rect(out, sx + gradient_w - swatch, ry, sx + gradient_w, ry + swatch, kOnTopDepth,
               rows[i].colour);
    }
    // Glyph cells are 12 units high with caps ~7 tall from the top; centre caps on the swatch.
    add_text(out, sx + gradient_w + pad, ry + 0.5 * (swatch - kTextCapHeight * u), rows[i].label,
             u, kInk);
  }
}

void add_caption(OverlayTriangles& out, const RenderScene& scene, const PictureLayout& layout,
                 int width) {
  if (scene.caption.empty()) return;
  const double u = layout.ui_scale;
  const double top = layout.caption_top;
  const double bottom = top + 2 * caption_padding(u) +
                        caption_line_height(u) * static_cast<double>(scene.caption.size());
  add_rect(out, 0, top, width, bottom, kOnTopDepth, kCaptionBand);
  for (std::size_t i = 0; i < scene.caption.size(); ++i) {
    add_text(out, caption_padding(u),
             top + caption_padding(u) + caption_line_height(u) * static_cast<double>(i) +
                 0.5 * (caption_line_height(u) - kTextCapHeight * u),
             scene.caption[i], u, kCaptionText);
  }
}

// Screen depth pulled towards the viewer, so lines and markers on the surface are not hidden
// by it (as the path).
ScreenPoint pulled(const Camera& camera, const Vec3& world, double by) {
  ScreenPoint p = camera.project(world);
  p.depth = std::clamp(p.depth - by, -0.998, 0.998);
  return p;
}

// Guard discs: a faded copy without depth test, then the full disc depth-tested, so a guard
// behind the surface shows faded, as the path does.
void add_guard_discs(SceneOverlays& out, const RenderScene& scene, const Camera& camera,
                     double u) {
  const double r = 4.5 * u, rim = std::max(1.0, 0.8 * u);
  for (const Vec3& g : scene.guards) {
    const ScreenPoint p = pulled(camera, g, 4e-3);
    add_disc(out.path_hidden, p.x, p.y, p.depth, r + rim, mix(kInk, kBackground, 0.55));
    add_disc(out.path_hidden, p.x, p.y, p.depth, r, mix(kGuardColour, kBackground, 0.55));
  }
  for (const Vec3& g : scene.guards) {
    const ScreenPoint p = pulled(camera, g, 4e-3);
    add_disc(out.path_visible, p.x, p.y, p.depth, r + rim, kInk);
    add_disc(out.path_visible, p.x, p.y, p.depth - 1e-4, r, kGuardColour);
  }
}

// Frusta as pyramid edges and the view outlines: faded copies in the hidden layer, full ones
// depth-tested.
void add_frusta(SceneOverlays& out, const RenderScene& scene, const Camera& camera, double u) {
  const double width = 0.6 + 0.6 * u;
  const auto draw = [&](const std::vector<Vec3>& line) {
    std::vector<ScreenPoint> pts;
    for (const Vec3& q : line) pts.push_back(pulled(camera, q, 2e-3));
    add_thick_polyline(out.path_hidden, pts,
                       std::vector<Rgb>(pts.size(), mix(kFrustumColour, kBackground, 0.6)),
                       0.6 * width);
    add_thick_polyline(out.path_visible, pts, std::vector<Rgb>(pts.size(), kFrustumColour),
                       width);
  };
  for (const FrustumMarker& f : scene.frusta) {
    draw({f.corners[0], f.corners[1], f.corners[2], f.corners[3], f.corners[0]});
    for (const Vec3& c : f.corners) draw({f.apex, c});
  }
  for (const auto& line : scene.view_outlines) draw(line);
}

void add_markers(OverlayTriangles& out, const RenderScene& scene, const Camera& camera,
                 double u) {
  const double r = 4.5 * u, rim = std::max(1.0, 0.8 * u);
  // Numbers on top, in tour order; a label that would overlap one already placed (or cover
  // another guard's disc centre) is left out, so hundreds of guards stay readable.
  const double ts = std::max(1.0, 0.85 * u);
  struct Box {
    double x0, y0, x1, y1;
  };
  std::vector<Box> placed;
  std::vector<ScreenPoint> centres;
  for (const Vec3& g : scene.guards) centres.push_back(camera.project(g));
  for (std::size_t i = 0; i < scene.guards.size(); ++i) {
    const ScreenPoint& p = centres[i];
    const std::string label = std::to_string(i + 1);
    const double w = text_width(label, ts), h = kTextCapHeight * ts, m = 1.5 * ts;
    const double lx = p.x + r + rim, ly = p.y - r - rim - h - 2 * m;
    const Box box{lx, ly, lx + w + 2 * m, ly + h + 2 * m};
    const auto overlaps = [&](const Box& b) {
      return box.x0 < b.x1 && b.x0 < box.x1 && box.y0 < b.y1 && b.y0 < box.y1;
    };
    if (std::any_of(placed.begin(), placed.end(), overlaps)) continue;
    const bool covers_disc = std::any_of(centres.begin(), centres.end(), [&](const ScreenPoint& c) {
      return c.x > box.x0 && c.x < box.x1 && c.y > box.y0 && c.y < box.y1;
    });
    if (covers_disc) continue;
    placed.push_back(box);
    add_rect(out, box.x0, box.y0, box.x1, box.y1, kOnTopDepth, kLabelBox);
    add_text(out, lx + m + 0.5 * ts, ly + m, label, ts, kLabelText);
  }
  if (scene.start) {
    const ScreenPoint p = camera.project(*scene.start);
    const double s = 6.0 * u;
    add_rect(out, p.x - s - rim, p.y - s - rim, p.x + s + rim, p.y + s + rim, kOnTopDepth, kInk);
    add_rect(out, p.x - s, p.y - s, p.x + s, p.y + s, kOnTopDepth, kStartColour);
    const double w = text_width("S", u);
    add_text(out, p.x - 0.5 * w + 0.5 * u, p.y - 0.5 * kTextCapHeight * u, "S", u, kInk);
  }
}

}  // namespace

PictureLayout picture_layout(const RenderScene& scene, int width, int height) {
  PictureLayout layout;
  layout.ui_scale = std::max(1.0, std::min(width, height) / 480.0);
  const double u = layout.ui_scale;
  double band = 0.0;
  if (!scene.caption.empty()) {
    band = 2 * caption_padding(u) + caption_line_height(u) * static_cast<double>(scene.caption.size());
  }
  // Never let the caption eat the whole picture: the model keeps at least half the height.
  band = std::min(band, 0.5 * height);
  layout.caption_top = height - band;
  layout.model_frame = {0, 0, width, std::max(1, static_cast<int>(std::floor(height - band)))};
  return layout;
}

Aabb scene_bounds(const RenderScene& scene) {
  Aabb box;
  if (scene.mesh && !scene.mesh->bbox.empty()) {
    box.add(scene.mesh->bbox.min);
    box.add(scene.mesh->bbox.max);
  }
  for (const auto& p : scene.path) box.add(p);
  for (const auto& g : scene.guards) box.add(g);
  for (const auto& f : scene.frusta) {
    box.add(f.apex);
    for (const auto& c : f.corners) box.add(c);
  }
  for (const auto& line : scene.view_outlines)
    for (const auto& q : line) box.add(q);
  if (scene.start) box.add(*scene.start);
  return box;
}

SceneOverlays build_overlays(const RenderScene& scene, const Camera& camera,
                             const PictureLayout& layout) {
  SceneOverlays out;
  const double u = layout.ui_scale;
  if (scene.path.size() >= 2) {
    std::vector<double> along(scene.path.size(), 0.0);
    for (std::size_t i = 1; i < scene.path.size(); ++i) {
      along[i] = along[i - 1] + (scene.path[i] - scene.path[i - 1]).norm();
    }
    const double total = along.back();
    const auto t_of = [&](std::size_t i) {
      return total > 0 ? along[i] / total
                       : static_cast<double>(i) / static_cast<double>(scene.path.size() - 1);
    };
    std::vector<ScreenPoint> pts;
    std::vector<Rgb> colours, faded;
    const auto emit = [&](const Vec3& world, double t) {
      ScreenPoint p = camera.project(world);
      // Pulled slightly towards the viewer so a path lying on the surface is not hidden by it.
      p.depth = std::clamp(p.depth - 2e-3, -0.998, 0.998);
      pts.push_back(p);
      colours.push_back(path_colour(t));
      faded.push_back(mix(colours.back(), kBackground, 0.55));
    };
    // Long segments are split so the colour ramp, which GL interpolates linearly between
    // vertices, follows the gradient's stops (at most 1/64 of the ramp per piece). The
    // projection is affine (orthographic), so splitting changes no position.
    constexpr double kRampStep = 1.0 / 64.0;
    emit(scene.path[0], 0.0);
    for (std::size_t i = 1; i < scene.path.size(); ++i) {
      const double t0 = t_of(i - 1), t1 = t_of(i);
      const int pieces = std::max(1, static_cast<int>(std::ceil((t1 - t0) / kRampStep)));
      for (int k = 1; k <= pieces; ++k) {
        const double f = static_cast<double>(k) / pieces;
        emit(scene.path[i - 1] + f * (scene.path[i] - scene.path[i - 1]), t0 + f * (t1 - t0));
      }
    }
    const double width = 1.0 + 2.0 * u;
    add_thick_polyline(out.path_hidden, pts, faded, 0.6 * width);
    add_thick_polyline(out.path_visible, pts, colours, width);
  }
  add_frusta(out, scene, camera, u);
  add_guard_discs(out, scene, camera, u);
  add_markers(out.on_top, scene, camera, u);
  add_legend(out.on_top, scene, layout);
  add_caption(out.on_top, scene, layout, camera.image_width);
  return out;
}

}  // namespace sightline::render
