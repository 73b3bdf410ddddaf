#pragma once
// Boundary pieces: the units of planar coverage. Every wall that needs inspection is split
// into n equal sub-segments, n = ceil(length / piece_length), so no piece is longer than the
// piece length and piece lengths sum exactly to the inspected length. Coverage is
// length-weighted: a piece counts as seen (its whole length) when its midpoint is seen.
// Walls with inspect = false (the exterior-mode rectangle) get no pieces.
#include <cstdint>
#include <vector>

#include "core/planar/polygon.hpp"

namespace sightline {

struct PlanarPiece {
  Vec2 a, b;            // end points, metres, along the wall's direction
  Vec2 centre;          // midpoint: the sample that decides visibility
  Vec2 normal;          // unit, into the free region
  double length = 0.0;  // metres
  std::uint32_t edge = 0;
};

struct PlanarPieceSet {
  std::vector<PlanarPiece> pieces;  // wall by wall, in wall order
  double piece_length = 0.0;        // the bound used, metres
  double total_length = 0.0;        // equals the workspace's inspect_length()
  std::size_t count() const { return pieces.size(); }
};

// Default piece length: the smaller of max_range / 20 and the bounding-box diagonal / 200
// (with no range limit, diagonal / 200).
double default_piece_length(const PlanarWorkspace& ws, double max_range);

// Throws ParameterError("piece_length") when piece_length is not a positive finite number or
// would create more than max_pieces pieces.
PlanarPieceSet make_pieces(const PlanarWorkspace& ws, double piece_length,
                           std::size_t max_pieces = 20'000'000);

}  // namespace sightline
