#pragma once
// The iso view's direction for a model: of the eight directions around it at the iso
// elevation (35.26° down, azimuths 45° apart), the one showing the most surface face-on, so a
// model is not drawn edge-on (a facade or plate at 45° to the axes, which the fixed iso
// direction sees along its plane).
#include "core/geometry/mesh.hpp"
#include "core/math.hpp"

namespace sightline::render {

// The classic iso direction (from the +x, -y, +z octant): render/camera.hpp's default.
Vec3 default_iso_forward();

// Projected surface area of `mesh` along unit `forward`: sum of area * |normal . forward|
// (overlaps counted; smallest when the model is seen edge-on).
double projected_area(const Mesh& mesh, const Vec3& forward);

// The viewing direction (unit, looking down) of the widest projected area among the eight;
// default_iso_forward() unless another shows at least 5 % more, so models with no preference
// keep the classic view. An empty mesh gives the default.
Vec3 widest_iso_forward(const Mesh& mesh);

}  // namespace sightline::render
