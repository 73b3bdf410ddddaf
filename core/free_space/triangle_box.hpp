#pragma once
// Exact triangle / axis-aligned box overlap by the separating-axis theorem (13 axes: the box's
// 3 face normals, the triangle's normal, and the 9 cross products of box axes with triangle
// edges). Touching counts as overlap, so a conservative rasterisation that uses it seals any
// closed surface: a curve from one side to the other passes through a voxel it touches.
#include "core/math.hpp"

namespace sightline {

// True when the closed triangle (a, b, c) and the closed box centre +- half meet.
bool triangle_box_overlap(const Vec3& centre, const Vec3& half, const Vec3& a, const Vec3& b,
                          const Vec3& c);

}  // namespace sightline
