#include "render/palette.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace sightline::render {
namespace {

// Piecewise-linear interpolation through evenly spaced colour stops, t in [0, 1].
template <std::size_t N>
Rgb interpolate(const std::array<Rgb, N>& stops, double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  const double f = t * static_cast<double>(N - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(f), N - 2);
  const double u = f - static_cast<double>(i);
  Rgb out{};
  for (int c = 0; c < 3; ++c) {
    const double v = (1.0 - u) * stops[i][c] + u * stops[i + 1][c];
    out[c] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
  }
  return out;
}

}  // namespace

Rgb coverage_colour(CoverageState state) {
  switch (state) {
    case CoverageState::Seen:
      return {70, 172, 98};
    case CoverageState::NotSeen:
      return {218, 60, 52};
    case CoverageState::Unreachable:
      return {122, 108, 150};
  }
  return kNeutralGrey;
}

Rgb guard_count_colour(std::size_t count, std::size_t max_count) {
  if (count == 0) return coverage_colour(CoverageState::NotSeen);
  max_count = std::max<std::size_t>(max_count, 1);
  count = std::min(count, max_count);
  // Pale yellow (seen once) to deep teal (seen by the most guards); blue stays below 200 so the
  // path remains distinguishable on a heat map.
  static constexpr std::array<Rgb, 4> kStops = {
      Rgb{250, 230, 120}, Rgb{150, 205, 90}, Rgb{40, 160, 130}, Rgb{30, 90, 120}};
  const double t = max_count == 1 ? 0.0
                                  : static_cast<double>(count - 1) / static_cast<double>(max_count - 1);
  return interpolate(kStops, t);
}

Rgb path_colour(double t) {
  static constexpr std::array<Rgb, 3> kStops = {Rgb{0, 200, 255}, Rgb{40, 90, 255},
                                                Rgb{200, 40, 220}};
  return interpolate(kStops, t);
}

}  // namespace sightline::render
