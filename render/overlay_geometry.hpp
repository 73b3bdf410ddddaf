#pragma once
// Screen-space 2D shapes tessellated into triangles on the CPU: thick polylines, discs,
// rectangles. Core-profile OpenGL has no wide lines or points, and doing this on the CPU keeps
// the output independent of driver line-rasterisation rules (and testable without a GPU).
#include <cstdint>
#include <vector>

#include "render/camera.hpp"
#include "render/image.hpp"

namespace sightline::render {

// One vertex as the overlay shader reads it. x, y in pixels (top-left origin, y down), z is the
// normalised depth in [-1, 1]. The layout matches stb_easy_font's quads (3 floats + 4 bytes).
struct OverlayVertex {
  float x = 0;
  float y = 0;
  float z = 0;
  std::uint8_t rgba[4] = {0, 0, 0, 255};
};
static_assert(sizeof(OverlayVertex) == 16, "the overlay shader reads a packed 16-byte vertex");

using OverlayTriangles = std::vector<OverlayVertex>;  // every 3 vertices are one triangle

OverlayVertex overlay_vertex(double x, double y, double z, const Rgb& colour);

// A polyline `width` pixels wide: one quad per segment, coloured from the colour of its first
// point to that of its second, plus round caps and round joins wherever the line turns by more
// than a sub-pixel amount, so corners have no gaps. `colours` has
// one entry per point. Depth is interpolated from the points. Zero-length segments are skipped.
void add_thick_polyline(OverlayTriangles& out, const std::vector<ScreenPoint>& points,
                        const std::vector<Rgb>& colours, double width);

// A filled disc centred at (x, y) of `radius` pixels, drawn as a fan of `segments` triangles.
void add_disc(OverlayTriangles& out, double x, double y, double z, double radius,
              const Rgb& colour, int segments = 24);

// An axis-aligned filled rectangle [x0, x1] x [y0, y1] in pixels.
void add_rect(OverlayTriangles& out, double x0, double y0, double x1, double y1, double z,
              const Rgb& colour);

}  // namespace sightline::render
