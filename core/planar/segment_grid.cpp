#include "core/planar/segment_grid.hpp"

#include <algorithm>
#include <cmath>

namespace sightline {

PlanarSegmentGrid::PlanarSegmentGrid(const PlanarWorkspace& ws) {
  const auto& V = ws.vertices();
  const auto& E = ws.edges();
  const Box2& b = ws.bounds();
  const Vec2 ext = b.extent();
  const double span = std::max({ext.x(), ext.y(), 1e-9});
  double mean = 0.0;
  for (const auto& e : E) mean += e.length;
  mean /= static_cast<double>(std::max<std::size_t>(E.size(), 1));
  const double area = std::max(ext.x(), span * 1e-3) * std::max(ext.y(), span * 1e-3);
  cell_ = std::max(std::sqrt(area / static_cast<double>(std::max<std::size_t>(E.size(), 1))),
                   0.5 * mean);
  // Keep the grid at most ~4M cells whatever the input.
  cell_ = std::max(cell_, span / 2048.0);
  inv_cell_ = 1.0 / cell_;
  const double pad = 1e-6 * span;
  origin_ = b.min - Vec2(pad, pad);
  nx_ = std::max(1, static_cast<int>(std::ceil((ext.x() + 2 * pad) / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((ext.y() + 2 * pad) / cell_)));
  const double tol = 1e-9 * span;  // walls touching a cell border are bucketed on both sides
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  std::vector<std::uint32_t> count(cells + 1, 0);
  auto for_cells = [&](const PlanarEdge& e, auto&& f) {
    const Vec2& p = V[e.a];
    const Vec2& q = V[e.b];
    const int x0 = cx(std::min(p.x(), q.x()) - tol), x1 = cx(std::max(p.x(), q.x()) + tol);
    const int y0 = cy(std::min(p.y(), q.y()) - tol), y1 = cy(std::max(p.y(), q.y()) + tol);
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) f(index(ix, iy));
  };
  for (const auto& e : E) for_cells(e, [&](std::size_t c) { ++count[c + 1]; });
  for (std::size_t c = 0; c < cells; ++c) count[c + 1] += count[c];
  start_ = count;
  ids_.resize(start_.back());
  for (std::uint32_t i = 0; i < E.size(); ++i)
    for_cells(E[i], [&](std::size_t c) { ids_[count[c]++] = i; });
}

// Cells by multiplication with the inverse side (a division per coordinate was a sixth of a
// floor plan's guard loop). Round-off at a border only moves a point to the neighbouring cell,
// and walls touching a border are bucketed on both sides.
int PlanarSegmentGrid::cx(double x) const {
  const double f = (x - origin_.x()) * inv_cell_;
  return f <= 0.0 ? 0 : (f >= nx_ - 1 ? nx_ - 1 : static_cast<int>(f));
}
int PlanarSegmentGrid::cy(double y) const {
  const double f = (y - origin_.y()) * inv_cell_;
  return f <= 0.0 ? 0 : (f >= ny_ - 1 ? ny_ - 1 : static_cast<int>(f));
}

template <class F>
bool PlanarSegmentGrid::walk(const Vec2& p, const Vec2& q, F&& f) const {
  int ix = cx(p.x()), iy = cy(p.y());
  const int ex = cx(q.x()), ey = cy(q.y());
  const Vec2 d = q - p;
  const int sx = d.x() > 0 ? 1 : (d.x() < 0 ? -1 : 0);
  const int sy = d.y() > 0 ? 1 : (d.y() < 0 ? -1 : 0);
  // Parametric distance (in units of the segment, t in [0, 1]) to the next cell border.
  auto first = [&](double o, double dd, int i, int s, double org) {
    if (s == 0) return kInfT;
    const double border = org + (s > 0 ? i + 1 : i) * cell_;
    return std::max(0.0, (border - o) / dd);
  };
  double tx = first(p.x(), d.x(), ix, sx, origin_.x());
  double ty = first(p.y(), d.y(), iy, sy, origin_.y());
  const double dtx = sx ? cell_ / std::abs(d.x()) : kInfT;
  const double dty = sy ? cell_ / std::abs(d.y()) : kInfT;
  // The walk ends at q's cell; the step bound guards against round-off loops.
  for (int steps = 0; steps <= nx_ + ny_ + 2; ++steps) {
    if (f(index(ix, iy))) return true;
    if (ix == ex && iy == ey) return false;
    if (tx < ty) {
      ix += sx;
      tx += dtx;
    } else {
      iy += sy;
      ty += dty;
    }
    if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return false;
  }
  return false;
}

bool PlanarSegmentGrid::segment_free(const PlanarWorkspace& ws, const Vec2& p, const Vec2& q,
                                     std::uint32_t skip) const {
  const auto& V = ws.vertices();
  const auto& E = ws.edges();
  if (p == q) return true;
  // A wall vertex w on the segment: the segment must stay in w's free cone on both sides.
  auto vertex_ok = [&](std::uint32_t v) {
    const Vec2& w = V[v];
    if (w != q && !ws.direction_free_at(v, p, q)) return false;
    if (w != p && !ws.direction_free_at(v, q, p)) return false;
    return true;
  };
  const bool blocked = walk(p, q, [&](std::size_t c) {
    for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
      const std::uint32_t i = ids_[k];
      if (i == skip) continue;
      const Vec2& a = V[E[i].a];
      const Vec2& b = V[E[i].b];
      const int o1 = orient(p, q, a), o2 = orient(p, q, b);
      if (o1 * o2 > 0) continue;
      const int o3 = orient(a, b, p), o4 = orient(a, b, q);
      if (o3 * o4 > 0) continue;
      if (o1 * o2 < 0 && o3 * o4 < 0) return true;  // proper crossing
      if (o1 == 0 && on_collinear_segment(p, q, a) && !vertex_ok(E[i].a)) return true;
      if (o2 == 0 && on_collinear_segment(p, q, b) && !vertex_ok(E[i].b)) return true;
      // An endpoint inside this wall (not at its vertices): leave into the free (left) side.
      if (o3 == 0 && p != a && p != b && on_collinear_segment(a, b, p) && o4 < 0) return true;
      if (o4 == 0 && q != a && q != b && on_collinear_segment(a, b, q) && o3 < 0) return true;
    }
    return false;
  });
  return !blocked;
}

double PlanarSegmentGrid::first_hit(const PlanarWorkspace& ws, const Vec2& o, const Vec2& d,
                                    double t_max) const {
  const auto& V = ws.vertices();
  const auto& E = ws.edges();
  const Box2& b = ws.bounds();
  // Clip the walk to the grid (walls all lie inside it).
  const double span = std::max(b.extent().x(), b.extent().y());
  const double len = std::min(t_max, 4.0 * span + (o - b.min).norm());
  const Vec2 q = o + len * d;
  double best = kInfT;
  walk(o, q, [&](std::size_t c) {
    for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
      const PlanarEdge& e = E[ids_[k]];
      const Vec2 a = V[e.a], ab = V[e.b] - V[e.a];
      const double den = cross2(d, ab);
      if (den == 0.0) continue;
      const Vec2 ao = a - o;
      const double t = cross2(ao, ab) / den;
      const double s = cross2(ao, d) / den;
      if (t >= 0.0 && s >= 0.0 && s <= 1.0 && t < best) best = t;
    }
    // Cells are visited in order along the ray: once the best hit is no farther than this
    // cell's far side we are done (a conservative bound: the cell's diagonal past its entry).
    if (best < kInfT) {
      const int ix = static_cast<int>(c % static_cast<std::size_t>(nx_));
      const int iy = static_cast<int>(c / static_cast<std::size_t>(nx_));
      const Vec2 lo = origin_ + Vec2(ix * cell_, iy * cell_);
      const Vec2 hit = o + best * d;
      if (hit.x() >= lo.x() && hit.x() <= lo.x() + cell_ && hit.y() >= lo.y() &&
          hit.y() <= lo.y() + cell_)
        return true;
    }
    return false;
  });
  return best <= t_max ? best : kInfT;
}

double PlanarSegmentGrid::distance_to_walls(const PlanarWorkspace& ws, const Vec2& p,
                                            double limit) const {
  const auto& V = ws.vertices();
  const auto& E = ws.edges();
  double best = limit;
  const double r = std::isfinite(limit) ? limit : cell_ * (nx_ + ny_);
  const int x0 = cx(p.x() - r), x1 = cx(p.x() + r), y0 = cy(p.y() - r), y1 = cy(p.y() + r);
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const std::size_t c = index(ix, iy);
      for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
        const PlanarEdge& e = E[ids_[k]];
        best = std::min(best, point_segment_distance(p, V[e.a], V[e.b]));
      }
    }
  return best;
}

bool PlanarSegmentGrid::keeps_clearance(const PlanarWorkspace& ws, const Vec2& p, const Vec2& q,
                                        double c) const {
  const auto& V = ws.vertices();
  const auto& E = ws.edges();
  const int reach = static_cast<int>(std::ceil(c / cell_));
  const bool violated = walk(p, q, [&](std::size_t cell) {
    const int ix = static_cast<int>(cell % static_cast<std::size_t>(nx_));
    const int iy = static_cast<int>(cell / static_cast<std::size_t>(nx_));
    for (int jy = std::max(0, iy - reach); jy <= std::min(ny_ - 1, iy + reach); ++jy)
      for (int jx = std::max(0, ix - reach); jx <= std::min(nx_ - 1, ix + reach); ++jx) {
        const std::size_t cc = index(jx, jy);
        for (std::uint32_t k = start_[cc]; k < start_[cc + 1]; ++k) {
          const PlanarEdge& e = E[ids_[k]];
          if (segment_segment_distance(p, q, V[e.a], V[e.b]) < c) return true;
        }
      }
    return false;
  });
  return !violated;
}

}  // namespace sightline
