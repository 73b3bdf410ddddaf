#pragma once
// The colours every Sightline picture uses, in one place so that images, legends and tests agree:
// coverage states of the surface, guard-count heat, the path gradient and the fixed scene colours.
#include <cstddef>

#include "render/image.hpp"

namespace sightline::render {

enum class CoverageState {
  Seen,         // some guard sees the triangle within the sensor's range and incidence limit
  NotSeen,      // reachable in principle, but no chosen guard sees it
  Unreachable,  // no admissible sensor position can see it at all
};

// Distinct hues for the three states (green / red / violet-grey), chosen to stay apart after
// shading and away from the blue path gradient.
Rgb coverage_colour(CoverageState state);

// Heat colour for a triangle seen by `count` guards, scaled so `max_count` is the hottest.
// count == 0 gives the NotSeen colour, so a heat map still shows holes in red.
// max_count < 1 is treated as 1; count > max_count is clamped.
Rgb guard_count_colour(std::size_t count, std::size_t max_count);

// Path colour at fraction t of its length (t clamped to [0, 1]): cyan at the start, through blue,
// to magenta at the end. Every value has blue >= 200, which no shaded surface colour reaches.
Rgb path_colour(double t);

// Surface colour when a scene gives no per-triangle colours.
inline constexpr Rgb kNeutralGrey = {176, 178, 182};
// Clear colour of the picture area.
inline constexpr Rgb kBackground = {238, 241, 245};
// Guard marker fill and the start marker fill.
inline constexpr Rgb kGuardColour = {255, 150, 20};
inline constexpr Rgb kFrustumColour = {40, 70, 200};
inline constexpr Rgb kStartColour = {255, 255, 255};

}  // namespace sightline::render
