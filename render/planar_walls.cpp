#include "render/planar_walls.hpp"

#include <cmath>

#include "core/error.hpp"

namespace sightline::render {
namespace {

// The band a -> b -> b - w n -> a - w n; counter-clockwise seen from +z whichever way the wall
// runs, so the face normal points at the top-view camera.
void add_band(RawMesh& raw, const Vec2& a, const Vec2& b, const Vec2& normal, double w) {
  const Vec2 off = -w * normal;
  const auto base = static_cast<std::uint32_t>(raw.vertices.size());
  for (const Vec2& p : {a, b, Vec2(b + off), Vec2(a + off)}) raw.vertices.push_back({p.x(), p.y(), 0.0});
  // The free side is to the left of a -> b, so a, b, b+off runs clockwise from above.
  raw.triangles.push_back({base, base + 2, base + 1});
  raw.triangles.push_back({base, base + 3, base + 2});
}

}  // namespace

PlanarWalls planar_walls(const PlanarWorkspace& ws, const PlanarPieceSet& pieces,
                         const std::vector<CoverageState>& states, double width) {
  if (states.size() != pieces.count()) {
    throw ParameterError("states", "need one coverage state per boundary piece");
  }
  if (!std::isfinite(width) || !(width > 0.0)) {
    throw ParameterError("width", "must be a positive number of metres");
  }
  RawMesh raw;
  std::vector<Rgb> colours;
  for (std::size_t i = 0; i < pieces.count(); ++i) {
    const PlanarPiece& p = pieces.pieces[i];
    add_band(raw, p.a, p.b, p.normal, width);
    colours.insert(colours.end(), 2, coverage_colour(states[i]));
  }
  for (const PlanarEdge& e : ws.edges()) {
    if (e.inspect) continue;
    add_band(raw, ws.vertices()[e.a], ws.vertices()[e.b], e.normal, width);
    colours.insert(colours.end(), 2, kNeutralGrey);
  }
  // No welding or flipping: the colours follow the triangle order exactly as built, and no
  // band is degenerate (pieces and width are positive), so build_mesh drops nothing.
  MeshBuildOptions mo;
  mo.weld = false;
  mo.orient_closed_outwards = false;
  PlanarWalls out{build_mesh(std::move(raw), mo), std::move(colours)};
  return out;
}

double default_wall_width(const PlanarWorkspace& ws) { return 0.005 * ws.bounds().diagonal(); }

}  // namespace sightline::render
