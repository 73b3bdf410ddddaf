#include "core/planar/heading_choice.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/math.hpp"
#include "core/planar/sector.hpp"

namespace sightline {

double best_heading(std::span<const Vec2> directions, std::span<const double> weights,
                    std::size_t target, double fov_rad) {
  const Vec2& aim = directions[target];
  const double toward = std::atan2(aim.y(), aim.x());
  if (fov_rad >= 2.0 * kPi - 2.0 * kHeadingSlack) return toward;
  // Windows of width w that contain the target (angle 0) start in [-w, 0]. One of the best
  // starts at an item: slide a best window anticlockwise until its start meets one (at the
  // latest the target itself). Angles are relative to the target, each item also at +-2 pi so
  // windows that cross the back are swept too (w < 2 pi: at most one copy per window).
  const double w = fov_rad > 4.0 * kHeadingSlack ? fov_rad - 2.0 * kHeadingSlack : 0.5 * fov_rad;
  struct Item {
    double angle, weight;
  };
  std::vector<Item> items;
  for (std::size_t i = 0; i < directions.size(); ++i) {
    const double r = i == target ? 0.0 : signed_angle(aim, directions[i]);
    for (double a : {r - 2.0 * kPi, r, r + 2.0 * kPi})
      if (a >= -w && a <= w) items.push_back({a, weights[i]});
  }
  std::stable_sort(items.begin(), items.end(),
                   [](const Item& a, const Item& b) { return a.angle < b.angle; });
  double sum = 0.0, best = -1.0, lo = 0.0, hi = 0.0;
  std::size_t end = 0;
  for (std::size_t s = 0; s < items.size() && items[s].angle <= 0.0; ++s) {
    while (end < items.size() && items[end].angle <= items[s].angle + w) sum += items[end++].weight;
    if (sum > best) best = sum, lo = items[s].angle, hi = items[end - 1].angle;
    sum -= items[s].weight;
  }
  // Centred on the counted items: each lies at least (fov - (hi - lo)) / 2 >= slack inside.
  double h = toward + 0.5 * (lo + hi);
  if (h > kPi) h -= 2.0 * kPi;
  if (h <= -kPi) h += 2.0 * kPi;
  return h;
}

}  // namespace sightline
