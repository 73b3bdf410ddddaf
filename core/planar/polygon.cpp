#include "core/planar/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "core/planar/segment_grid.hpp"

namespace sightline {

namespace {

std::string where(const Vec2& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

double signed_area(std::span<const Vec2> pts) {
  double a = 0.0;
  for (std::size_t i = 0, n = pts.size(); i < n; ++i) a += cross2(pts[i], pts[(i + 1) % n]);
  return 0.5 * a;
}

// Even-odd crossing test of p against one ring (half-open rule on y).
bool inside_ring(std::span<const Vec2> pts, const Vec2& p) {
  bool in = false;
  for (std::size_t i = 0, n = pts.size(), j = n - 1; i < n; j = i++) {
    const Vec2& a = pts[i];
    const Vec2& b = pts[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x) in = !in;
    }
  }
  return in;
}

}  // namespace

void PlanarWorkspace::add_ring(std::vector<Vec2> pts, bool inspect, std::uint32_t source) {
  const std::string name = "ring " + std::to_string(source);
  for (const auto& p : pts)
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
      throw GeometryError(name + " has a non-finite coordinate");
  // Merge repeated consecutive vertices (incl. the closing copy of the first vertex).
  std::vector<Vec2> clean;
  for (const auto& p : pts)
    if (clean.empty() || clean.back() != p) clean.push_back(p);
  while (clean.size() > 1 && clean.back() == clean.front()) clean.pop_back();
  if (clean.size() < 3) throw GeometryError(name + " has fewer than 3 distinct vertices");
  if (signed_area(clean) == 0.0) throw GeometryError(name + " has zero area");
  PlanarRing ring;
  ring.first = static_cast<std::uint32_t>(vertices_.size());
  ring.count = static_cast<std::uint32_t>(clean.size());
  ring.inspect = inspect;
  rings_.push_back(ring);
  for (const auto& p : clean) vertices_.push_back(p);
}

void PlanarWorkspace::finish() {
  // Orientation by nesting depth: rings do not touch (checked below), so one vertex decides
  // whether a ring lies inside another.
  const std::size_t nr = rings_.size();
  for (std::size_t r = 0; r < nr; ++r) {
    const PlanarRing& ring = rings_[r];
    std::span<Vec2> pts(vertices_.data() + ring.first, ring.count);
    int depth = 0;
    for (std::size_t s = 0; s < nr; ++s) {
      if (s == r) continue;
      std::span<const Vec2> other(vertices_.data() + rings_[s].first, rings_[s].count);
      if (inside_ring(other, pts[0])) ++depth;
    }
    const bool want_ccw = depth % 2 == 0;
    if ((signed_area(pts) > 0) != want_ccw) std::reverse(pts.begin(), pts.end());
  }
  edges_.clear();
  prev_.assign(vertices_.size(), 0);
  inspect_length_ = 0.0;
  bounds_ = Box2{};
  for (std::uint32_t r = 0; r < nr; ++r) {
    const PlanarRing& ring = rings_[r];
    for (std::uint32_t k = 0; k < ring.count; ++k) {
      const std::uint32_t a = ring.first + k;
      const std::uint32_t b = ring.first + (k + 1) % ring.count;
      PlanarEdge e;
      e.a = a;
      e.b = b;
      e.ring = r;
      const Vec2 d = vertices_[b] - vertices_[a];
      e.length = d.norm();
      e.normal = Vec2(-d.y(), d.x()) / e.length;
      e.inspect = ring.inspect;
      if (e.inspect) inspect_length_ += e.length;
      edges_.push_back(e);
      prev_[b] = a;
      bounds_.add(vertices_[a]);
    }
  }

  // Simplicity: no two walls may share a point unless they are consecutive on a ring, and
  // consecutive walls may not fold back onto each other.
  for (std::uint32_t v = 0; v < vertices_.size(); ++v) {
    const Vec2& a = vertices_[prev_[v]];
    const Vec2& w = vertices_[v];
    const Vec2& b = vertices_[next(v)];
    if (orient(a, w, b) == 0 && (w - a).dot(b - w) < 0)
      throw GeometryError("ring " + std::to_string(edges_[v].ring) + " folds back on itself at " +
                          where(w));
  }
  const PlanarSegmentGrid grid(*this);
  grid.for_each_candidate_pair([&](std::uint32_t i, std::uint32_t j, std::size_t) {
    const PlanarEdge& ei = edges_[i];
    const PlanarEdge& ej = edges_[j];
    // Consecutive walls share their vertex by construction; the fold-back test above covers
    // the only other way they can meet.
    if (ei.b == ej.a || ej.b == ei.a) return;
    if (!segments_intersect(vertices_[ei.a], vertices_[ei.b], vertices_[ej.a], vertices_[ej.b]))
      return;
    if (ei.ring == ej.ring)
      throw GeometryError("ring " + std::to_string(ei.ring) + " intersects itself near " +
                          where(vertices_[ei.a]));
    throw GeometryError("rings " + std::to_string(ei.ring) + " and " + std::to_string(ej.ring) +
                        " cross or touch near " + where(vertices_[ei.a]));
  });
}

PlanarWorkspace PlanarWorkspace::interior(std::span<const PlanarPolygon> polygons) {
  if (polygons.empty()) throw GeometryError("no polygon given");
  PlanarWorkspace ws;
  std::uint32_t r = 0;
  for (const auto& poly : polygons) {
    ws.add_ring(poly.outer, true, r++);
    for (const auto& h : poly.holes) ws.add_ring(h, true, r++);
  }
  ws.finish();
  return ws;
}

double PlanarWorkspace::default_margin(std::span<const PlanarPolygon> polygons) {
  Box2 b;
  for (const auto& poly : polygons)
    for (const auto& p : poly.outer) b.add(p);
  return 0.2 * b.diagonal();
}

PlanarWorkspace PlanarWorkspace::exterior(std::span<const PlanarPolygon> polygons, double margin) {
  if (polygons.empty()) throw GeometryError("no polygon given");
  if (!std::isfinite(margin) || !(margin > 0.0))
    throw ParameterError("margin", "must be a positive number of metres");
  Box2 b;
  for (const auto& poly : polygons)
    for (const auto& p : poly.outer) b.add(p);
  PlanarWorkspace ws;
  const Vec2 lo = b.min - Vec2(margin, margin), hi = b.max + Vec2(margin, margin);
  // Ring 0 is the rectangle; its edges need no inspection (the paper marks it guarded).
  ws.add_ring({lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}}, false, 0);
  std::uint32_t r = 1;
  for (const auto& poly : polygons) {
    ws.add_ring(poly.outer, true, r++);
    for (const auto& h : poly.holes) ws.add_ring(h, true, r++);
  }
  ws.finish();
  return ws;
}

int PlanarWorkspace::turn(std::uint32_t v) const {
  return orient(vertices_[prev_[v]], vertices_[v], vertices_[next(v)]);
}

std::vector<std::uint32_t> PlanarWorkspace::reflex_vertices() const {
  std::vector<std::uint32_t> out;
  for (std::uint32_t v = 0; v < vertices_.size(); ++v)
    if (turn(v) < 0) out.push_back(v);
  return out;
}

bool PlanarWorkspace::direction_free_at(std::uint32_t v, const Vec2& s, const Vec2& t) const {
  // The free cone at w runs counter-clockwise from (b - w) to (a - w).
  const Vec2& a = vertices_[prev_[v]];
  const Vec2& w = vertices_[v];
  const Vec2& b = vertices_[next(v)];
  const int s1 = cross_sign(w, b, s, t);  // (b - w) x d
  const int s2 = cross_sign(s, t, w, a);  // d x (a - w)
  const int tv = orient(a, w, b);
  if (tv > 0) return s1 >= 0 && s2 >= 0;
  if (tv == 0) return s1 >= 0;
  return !(s1 < 0 && s2 < 0);  // reflex: blocked only strictly inside the obstacle's wedge
}

bool PlanarWorkspace::contains(const Vec2& p) const {
  bool in = false;
  for (const auto& ring : rings_)
    if (inside_ring(std::span<const Vec2>(vertices_.data() + ring.first, ring.count), p)) in = !in;
  return in;
}

}  // namespace sightline
