#pragma once
// The heading of a floor-plan sector that sees the most weight with one item always in view:
// the best window placement over the items' directions (a 1D sweep). Items are what a viewpoint
// sees (unguarded wall pieces, occlusion already settled), given by their directions from it.
#include <cstddef>
#include <span>

#include "core/planar/predicates.hpp"

namespace sightline {

// Kept between every chosen item and the sector's edges, radians, so that the in-view test
// (SectorView::contains) agrees with the choice despite round-off.
inline constexpr double kHeadingSlack = 1e-9;

// directions[i] (nonzero) and weights[i] >= 0 describe item i; `target` < directions.size()
// must be in view. Returns the heading (radians, (-pi, pi]) of a sector of full angle fov_rad
// (in (0, 2 pi]) whose in-view items weigh the most; every item it counts lies at least
// kHeadingSlack inside the sector, the target included. Ties go to the window that starts
// furthest clockwise from the target. With fov_rad >= 2 pi - 2 kHeadingSlack everything is in
// view and the heading points at the target.
double best_heading(std::span<const Vec2> directions, std::span<const double> weights,
                    std::size_t target, double fov_rad);

}  // namespace sightline
