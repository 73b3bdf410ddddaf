#pragma once
// Everything one picture shows, as plain data. Independent of the planner: callers translate their
// results (coverage, tour, guards) into this. Nothing here is owned except by value; `mesh` must
// outlive every render call that uses the scene.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "core/geometry/mesh.hpp"
#include "render/image.hpp"
#include "render/palette.hpp"

namespace sightline::render {

struct LegendEntry {
  Rgb colour;
  std::string label;  // printable ASCII; other bytes are drawn as '?'
};

// A camera guard's view frustum as a small pyramid: apex and the four far corners, in order
// around the rectangle.
struct FrustumMarker {
  Vec3 apex;
  std::array<Vec3, 4> corners;
};

struct RenderScene {
  // The surface; may be null to draw only the path and markers.
  const Mesh* mesh = nullptr;
  // One colour per mesh triangle, or empty for kNeutralGrey everywhere. Any other size is a
  // ParameterError at render time.
  std::vector<Rgb> triangle_colours;
  // The tour as a polyline in world coordinates, drawn from start (t = 0) to end (t = 1) with
  // path_colour(t) by arc length. Fewer than two points draws no line.
  std::vector<Vec3> path;
  // Guard positions in tour order; drawn as discs numbered 1..n (faded where the surface hides
  // them). Labels that would overlap an earlier one are left out.
  std::vector<Vec3> guards;
  // Camera guards' frusta, drawn as thin pyramids (faded where hidden).
  std::vector<FrustumMarker> frusta;
  // Other view outlines (a floor-plan guard's sector: apex, arc, apex; a camera guard's short
  // view ray when there are too many guards for frusta), drawn as polylines in the frusta's
  // style.
  std::vector<std::vector<Vec3>> view_outlines;
  // The robot's start, drawn as a distinct square marker labelled "S".
  std::optional<Vec3> start;
  // Caption band lines (e.g. mesh name, coverage, guards, path length), drawn top to bottom.
  std::vector<std::string> caption;
  // Legend rows; a row for the path gradient is added automatically when the path is drawn.
  std::vector<LegendEntry> legend;
};

// Per-triangle colours from coverage states: coverage_colour(states[i]) for each triangle.
std::vector<Rgb> colours_for_coverage(const std::vector<CoverageState>& states);

// Legend rows for the three coverage states ("seen", "not seen", "unreachable").
std::vector<LegendEntry> coverage_legend();

}  // namespace sightline::render
