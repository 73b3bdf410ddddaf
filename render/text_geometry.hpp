#pragma once
// Text as screen-space triangles, from the public-domain stb_easy_font segment font (Debian's
// libstb-dev). A font built from quads needs no texture, no font file on the machine and no
// rasteriser state, so the same string is the same triangles everywhere.
#include <string>

#include "render/image.hpp"
#include "render/overlay_geometry.hpp"

namespace sightline::render {

// The font's native cell: glyphs are about 7 units tall (caps), lines 12 units apart.
inline constexpr double kTextLineHeight = 12.0;
inline constexpr double kTextCapHeight = 7.0;

// Appends `text` with its top-left corner at (x, y) pixels, glyph units scaled by `scale`.
// Only printable ASCII is drawn; other bytes become '?'. Newlines start a new line.
void add_text(OverlayTriangles& out, double x, double y, const std::string& text, double scale,
              const Rgb& colour);

// Width in pixels of the widest line of `text` at `scale`.
double text_width(const std::string& text, double scale);

}  // namespace sightline::render
