#include "core/planar/pieces.hpp"

#include <cmath>

#include "core/error.hpp"

namespace sightline {

double default_piece_length(const PlanarWorkspace& ws, double max_range) {
  const double by_size = ws.bounds().diagonal() / 200.0;
  return std::isfinite(max_range) ? std::min(max_range / 20.0, by_size) : by_size;
}

PlanarPieceSet make_pieces(const PlanarWorkspace& ws, double piece_length, std::size_t max_pieces) {
  if (!std::isfinite(piece_length) || !(piece_length > 0.0))
    throw ParameterError("piece_length", "must be a positive number of metres");
  const auto& V = ws.vertices();
  std::size_t total = 0;
  for (const auto& e : ws.edges()) {
    if (!e.inspect) continue;
    total += static_cast<std::size_t>(std::ceil(e.length / piece_length));
    if (total > max_pieces)
      throw ParameterError("piece_length", "too small: more than " + std::to_string(max_pieces) +
                                               " boundary pieces");
  }
  PlanarPieceSet set;
  set.piece_length = piece_length;
  set.pieces.reserve(total);
  for (std::uint32_t i = 0; i < ws.edges().size(); ++i) {
    const PlanarEdge& e = ws.edges()[i];
    if (!e.inspect) continue;
    const auto n = static_cast<std::size_t>(std::ceil(e.length / piece_length));
    const Vec2& a = V[e.a];
    const Vec2 d = V[e.b] - a;
    for (std::size_t k = 0; k < n; ++k) {
      PlanarPiece p;
      p.a = a + d * (static_cast<double>(k) / static_cast<double>(n));
      p.b = k + 1 == n ? V[e.b] : a + d * (static_cast<double>(k + 1) / static_cast<double>(n));
      p.centre = a + d * ((static_cast<double>(k) + 0.5) / static_cast<double>(n));
      p.normal = e.normal;
      p.length = e.length / static_cast<double>(n);
      p.edge = i;
      set.total_length += p.length;
      set.pieces.push_back(p);
    }
  }
  return set;
}

}  // namespace sightline
