#include "core/planar/visibility.hpp"

#include <algorithm>
#include <cmath>

namespace sightline {

PlanarVisibility::PlanarVisibility(const PlanarScene& scene, const PlanarPieceSet& pieces,
                                   const SensorConstraints& constraints)
    : scene_(scene), pieces_(pieces), constraints_(constraints) {
  constraints_.validate();
  cos_limit_ = constraints_.cos_max_incidence();
  const Box2& b = scene.workspace().bounds();
  const double diag = b.diagonal();
  if (std::isfinite(constraints_.max_range) && constraints_.max_range < 0.5 * diag) {
    // Cells of half the range: a range query touches at most 5 x 5 cells.
    bucketed_ = true;
    cell_ = std::max(0.5 * constraints_.max_range, diag / 4096.0);
    origin_ = b.min;
    nx_ = std::max(1, static_cast<int>(std::ceil(b.extent().x() / cell_)) + 1);
    ny_ = std::max(1, static_cast<int>(std::ceil(b.extent().y() / cell_)) + 1);
    const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
    std::vector<std::uint32_t> count(cells + 1, 0);
    auto cell_of = [&](const Vec2& p) {
      const int ix = std::clamp(static_cast<int>((p.x() - origin_.x()) / cell_), 0, nx_ - 1);
      const int iy = std::clamp(static_cast<int>((p.y() - origin_.y()) / cell_), 0, ny_ - 1);
      return static_cast<std::size_t>(iy) * nx_ + ix;
    };
    for (const auto& p : pieces.pieces) ++count[cell_of(p.centre) + 1];
    for (std::size_t c = 0; c < cells; ++c) count[c + 1] += count[c];
    start_ = count;
    ids_.resize(pieces.count());
    // Ids are inserted in increasing order, so each cell's list is ascending.
    for (std::uint32_t i = 0; i < pieces.count(); ++i) ids_[count[cell_of(pieces.pieces[i].centre)]++] = i;
  }
}

bool PlanarVisibility::within_constraints(std::uint32_t id, const Vec2& v) const {
  const PlanarPiece& p = pieces_.pieces[id];
  const Vec2 d = v - p.centre;
  const double dist2 = d.squaredNorm();
  if (dist2 > constraints_.max_range * constraints_.max_range) return false;
  if (dist2 < constraints_.min_range * constraints_.min_range) return false;
  const double c = p.normal.dot(d);
  // c / |d| >= cos_limit without the square root; c > 0 rejects grazing views.
  return c > 0.0 && c * c >= cos_limit_ * cos_limit_ * dist2;
}

bool PlanarVisibility::sees(const Vec2& v, std::uint32_t id, const SectorView* view) const {
  if (!within_constraints(id, v)) return false;
  const PlanarPiece& p = pieces_.pieces[id];
  if (view && !view->contains(p.centre - v)) return false;
  return scene_.segment_free(p.centre, v, p.edge);
}

void PlanarVisibility::visible_from(const Vec2& v, std::vector<std::uint32_t>& seen,
                                    std::span<const std::uint8_t> skip, std::size_t* tests,
                                    const SectorView* view) const {
  seen.clear();
  std::size_t walked = 0;
  auto consider = [&](std::uint32_t id) {
    if (!skip.empty() && skip[id]) return;
    if (!within_constraints(id, v)) return;
    const PlanarPiece& p = pieces_.pieces[id];
    if (view && !view->contains(p.centre - v)) return;
    ++walked;
    if (scene_.segment_free(p.centre, v, p.edge)) seen.push_back(id);
  };
  if (bucketed_) {
    const double r = constraints_.max_range;
    const int x0 = std::clamp(static_cast<int>((v.x() - r - origin_.x()) / cell_), 0, nx_ - 1);
    const int x1 = std::clamp(static_cast<int>((v.x() + r - origin_.x()) / cell_), 0, nx_ - 1);
    const int y0 = std::clamp(static_cast<int>((v.y() - r - origin_.y()) / cell_), 0, ny_ - 1);
    const int y1 = std::clamp(static_cast<int>((v.y() + r - origin_.y()) / cell_), 0, ny_ - 1);
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) {
        const std::size_t c = static_cast<std::size_t>(iy) * nx_ + ix;
        for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) consider(ids_[k]);
      }
    std::sort(seen.begin(), seen.end());
  } else {
    const auto n = static_cast<std::uint32_t>(pieces_.count());
    for (std::uint32_t id = 0; id < n; ++id) consider(id);
  }
  if (tests) *tests += walked;
}

double PlanarVisibility::visible_length(const Vec2& v, std::span<const std::uint8_t> skip) const {
  thread_local std::vector<std::uint32_t> seen;
  visible_from(v, seen, skip);
  double len = 0.0;
  for (auto id : seen) len += pieces_.pieces[id].length;
  return len;
}

}  // namespace sightline
