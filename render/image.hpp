#pragma once
// An 8-bit RGB raster as the renderer produces it and the PNG writer consumes it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sightline::render {

using Rgb = std::array<std::uint8_t, 3>;

// Row-major, top row first, 3 bytes (R, G, B) per pixel, no row padding:
// pixels.size() == width * height * 3.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;

  // Colour of pixel (x, y), x to the right and y downwards from the top-left corner.
  // Precondition: 0 <= x < width, 0 <= y < height.
  Rgb at(int x, int y) const {
    const std::size_t i =
        (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3;
    return {pixels[i], pixels[i + 1], pixels[i + 2]};
  }
};

}  // namespace sightline::render
