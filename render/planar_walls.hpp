#pragma once
// A floor plan as something the 3D renderer can draw from above. A wall is a line, which has no
// area in a top view (and a vertical wall quad is seen edge-on), so each boundary piece becomes
// a flat band at z = 0 on the wall's solid side, `width` metres deep, coloured by its coverage
// state. Bands lie behind the walls, never over the free region, so guards and the path drawn
// in the free region are not covered by them. Walls that need no inspection (the exterior-mode
// rectangle) are drawn in neutral grey.
#include <vector>

#include "core/geometry/mesh.hpp"
#include "core/planar/pieces.hpp"
#include "render/image.hpp"
#include "render/palette.hpp"

namespace sightline::render {

struct PlanarWalls {
  Mesh mesh;                 // two triangles per band, facing +z
  std::vector<Rgb> colours;  // one per triangle
};

// `states` has one entry per piece. Throws ParameterError("states") for a wrong count and
// ParameterError("width") unless width is positive and finite.
PlanarWalls planar_walls(const PlanarWorkspace& ws, const PlanarPieceSet& pieces,
                         const std::vector<CoverageState>& states, double width);

// A band depth that reads well at 1600 x 1200: half a percent of the plan's diagonal.
double default_wall_width(const PlanarWorkspace& ws);

}  // namespace sightline::render
