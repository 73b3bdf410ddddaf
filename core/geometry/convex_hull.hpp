#pragma once
// The convex hull of points projected onto the xy plane (Andrew's monotone chain).
#include <vector>

#include "core/math.hpp"

namespace sightline {

// Hull vertices (z = 0) counter-clockwise from the lowest-x (then lowest-y) point, collinear
// points dropped. Fewer than 3 distinct points: those points. O(n log n).
std::vector<Vec3> convex_hull_xy(std::vector<Vec3> points);

}  // namespace sightline
