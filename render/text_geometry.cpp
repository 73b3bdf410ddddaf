#include "render/text_geometry.hpp"

#include <vector>

#include <stb/stb_easy_font.h>

namespace sightline::render {
namespace {

std::string printable(const std::string& text) {
  std::string s = text;
  for (char& c : s) {
    if (c != '\n' && (c < 32 || c > 126)) c = '?';
  }
  return s;
}

}  // namespace

void add_text(OverlayTriangles& out, double x, double y, const std::string& text, double scale,
              const Rgb& colour) {
  std::string s = printable(text);
  if (s.empty()) return;
  // The documentation budgets ~270 bytes per character; give generous room so nothing truncates.
  std::vector<OverlayVertex> quads(s.size() * 80 + 64);
  unsigned char rgba[4] = {colour[0], colour[1], colour[2], 255};
  const int n = stb_easy_font_print(0.0f, 0.0f, s.data(), rgba, quads.data(),
                                    static_cast<int>(quads.size() * sizeof(OverlayVertex)));
  for (int q = 0; q < n; ++q) {
    OverlayVertex v[4];
    for (int k = 0; k < 4; ++k) {
      v[k] = quads[static_cast<std::size_t>(q) * 4 + static_cast<std::size_t>(k)];
      v[k].x = static_cast<float>(x + scale * v[k].x);
      v[k].y = static_cast<float>(y + scale * v[k].y);
      v[k].z = -1.0f;
      v[k].rgba[3] = 255;
    }
    out.insert(out.end(), {v[0], v[1], v[2], v[0], v[2], v[3]});
  }
}

double text_width(const std::string& text, double scale) {
  std::string s = printable(text);
  return scale * stb_easy_font_width(s.data());
}

}  // namespace sightline::render
