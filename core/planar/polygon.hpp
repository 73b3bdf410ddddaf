#pragma once
// Planar workspaces: polygons with holes, in metres, as floor plans.
//
// Input is a list of polygons (outer ring + hole rings, each a closed vertex list; a repeated
// closing vertex is dropped). The free region is the even-odd interior of all rings together,
// so MultiPolygons, holes and islands inside holes all work. After normalisation every ring is
// oriented so the free region lies to the LEFT of each directed edge (a ring nested in an even
// number of other rings runs counter-clockwise, odd: clockwise); edge normals are the left
// normals, pointing into the free region.
//
// Validation (GeometryError): every coordinate finite, every ring >= 3 distinct vertices and
// non-zero area, no ring crosses or touches itself or another ring (consecutive duplicate
// vertices are merged, collinear consecutive edges are kept, a spike that folds back is an
// error). Touching rings are rejected rather than merged so that "inside" is never ambiguous.
//
// Exterior inspection (the paper's trick): the shapes are wrapped in an enclosing rectangle
// `margin` metres beyond their bounding box; the rectangle's edges are marked inspect = false
// (they never need covering) and each shape's outer ring becomes a hole of the free region.
#include <cstdint>
#include <span>
#include <vector>

#include "core/planar/predicates.hpp"

namespace sightline {

struct PlanarPolygon {
  std::vector<Vec2> outer;               // metres
  std::vector<std::vector<Vec2>> holes;  // metres
};

struct Box2 {
  Vec2 min{1e300, 1e300};
  Vec2 max{-1e300, -1e300};
  void add(const Vec2& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  bool empty() const { return !(min.x() <= max.x() && min.y() <= max.y()); }
  Vec2 extent() const { return max - min; }
  double diagonal() const { return empty() ? 0.0 : extent().norm(); }
};

struct PlanarEdge {
  std::uint32_t a = 0, b = 0;  // vertex ids; edge i always starts at vertex i
  std::uint32_t ring = 0;
  Vec2 normal{0, 0};           // unit left normal: points into the free region
  double length = 0.0;         // metres
  bool inspect = true;         // false for the exterior-mode rectangle
};

struct PlanarRing {
  std::uint32_t first = 0;  // first vertex/edge id
  std::uint32_t count = 0;
  bool inspect = true;
};

class PlanarWorkspace {
 public:
  // The interior of the polygons is free. Throws GeometryError on invalid rings.
  static PlanarWorkspace interior(std::span<const PlanarPolygon> polygons);
  // The outside of the polygons, inside an enclosing rectangle `margin` metres (> 0) beyond
  // their bounding box, is free. Throws ParameterError("margin") or GeometryError.
  static PlanarWorkspace exterior(std::span<const PlanarPolygon> polygons, double margin);
  // The default exterior margin: a fifth of the shapes' bounding-box diagonal (room to stand
  // back from every wall; with a range limit beyond it the rectangle still bounds the search).
  static double default_margin(std::span<const PlanarPolygon> polygons);

  const std::vector<Vec2>& vertices() const { return vertices_; }
  const std::vector<PlanarEdge>& edges() const { return edges_; }
  const std::vector<PlanarRing>& rings() const { return rings_; }
  const Box2& bounds() const { return bounds_; }
  // Vertex before / after vertex v along its ring (edges prev(v) -> v and v -> next(v)).
  std::uint32_t prev(std::uint32_t v) const { return prev_[v]; }
  std::uint32_t next(std::uint32_t v) const { return edges_[v].b; }

  // Turn at vertex v, exact: +1 convex (free angle < 180 deg), 0 straight, -1 reflex.
  int turn(std::uint32_t v) const;
  // Reflex vertices (free angle > 180 deg), ascending: the corners shortest paths bend around.
  std::vector<std::uint32_t> reflex_vertices() const;
  // Is direction (t - s) inside the closed free cone at vertex v? (Exact.)
  bool direction_free_at(std::uint32_t v, const Vec2& s, const Vec2& t) const;

  // Even-odd point-in-free-region test; points on the boundary may go either way.
  bool contains(const Vec2& p) const;
  // Total length of the edges that need inspection, metres.
  double inspect_length() const { return inspect_length_; }

 private:
  void add_ring(std::vector<Vec2> points, bool inspect, std::uint32_t source_index);
  void finish();  // orientation, normals, validation

  std::vector<Vec2> vertices_;
  std::vector<PlanarEdge> edges_;
  std::vector<PlanarRing> rings_;
  std::vector<std::uint32_t> prev_;
  Box2 bounds_;
  double inspect_length_ = 0.0;
};

}  // namespace sightline
