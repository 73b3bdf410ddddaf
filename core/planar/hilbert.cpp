#include "core/planar/hilbert.hpp"

#include <map>
#include <set>
#include <utility>

#include "core/error.hpp"

namespace sightline {

namespace {

// Position of step d along the Hilbert curve on a side x side grid (side a power of two):
// undo one quadrant rotation per level, coarsest last.
std::pair<int, int> hilbert_point(int side, int d) {
  int x = 0, y = 0;
  for (int s = 1; s < side; s *= 2) {
    const int rx = 1 & (d / 2);
    const int ry = 1 & (d ^ rx);
    if (ry == 0) {
      if (rx == 1) {
        x = s - 1 - x;
        y = s - 1 - y;
      }
      std::swap(x, y);
    }
    x += s * rx;
    y += s * ry;
    d /= 4;
  }
  return {x, y};
}

}  // namespace

PlanarPolygon hilbert_polygon(int order) {
  if (order < 1 || order > 8) throw ParameterError("order", "must be in [1, 8]");
  const int side = 1 << order;
  std::set<std::pair<int, int>> squares;
  squares.insert({-1, 0});  // the entrance
  std::pair<int, int> last{0, 0};
  for (int d = 0; d < side * side; ++d) {
    const auto [x, y] = hilbert_point(side, d);
    squares.insert({2 * x, 2 * y});
    if (d > 0) squares.insert({last.first + x, last.second + y});  // the step between
    last = {x, y};
  }
  // Boundary unit edges, counter-clockwise around each square, where the neighbour is empty.
  std::map<std::pair<int, int>, std::pair<int, int>> next;
  auto empty = [&](int i, int j) { return !squares.count({i, j}); };
  for (const auto& [i, j] : squares) {
    if (empty(i, j - 1)) next[{i, j}] = {i + 1, j};
    if (empty(i + 1, j)) next[{i + 1, j}] = {i + 1, j + 1};
    if (empty(i, j + 1)) next[{i + 1, j + 1}] = {i, j + 1};
    if (empty(i - 1, j)) next[{i, j + 1}] = {i, j};
  }
  PlanarPolygon poly;
  const auto begin = next.begin()->first;
  auto at = begin;
  do {
    poly.outer.emplace_back(at.first, at.second);
    at = next.at(at);
  } while (at != begin && poly.outer.size() <= next.size());
  return poly;
}

}  // namespace sightline
