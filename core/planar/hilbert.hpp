#pragma once
// The Hilbert polygon: a thick-walled corridor that follows the Hilbert curve of a given
// order, in the spirit of the instances LEDA generates (the paper's Figures 4 and 5).
//
// Construction (unit = 1 m): the curve of order n visits the 2^n x 2^n points (x, y); each
// point becomes the unit square at (2x, 2y) and each curve step the square between its two
// points, so corridors are 1 m wide and walls between neighbouring passes 1 m thick. One more
// square at (-1, 0) is an entrance before the curve's start. The free region is the union of
// these m = 2 * 4^n squares; it is a simple polygon (squares only meet consecutive ones
// along a side), and its boundary keeps every collinear unit edge, so it has 2m + 2 =
// 4^(n+1) + 2 unit edges: 66 at order 2, 258 at order 3, 1026 at order 4 (the paper's
// Figure 5 count). Without the entrance it would be 4^(n+1).
#include <vector>

#include "core/planar/polygon.hpp"

namespace sightline {

// Order in [1, 8]; throws ParameterError("order") otherwise. Counter-clockwise outer ring.
PlanarPolygon hilbert_polygon(int order);

}  // namespace sightline
