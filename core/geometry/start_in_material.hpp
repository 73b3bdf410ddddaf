#pragma once
// A start inside material: the surface, as its file winds it, encloses the start (generalized
// winding number > 0.5; core/geometry/winding_number.hpp). One-sided inspection would then have
// to turn the object inside out to see anything (the facing step flips what faces away from the
// reachable space), and place guards inside solid material. Holds on open meshes too: a skin
// with gaps still reads close to 1 inside.
//
// The file's winding decides, not the mesh's: build_mesh turns a closed inward-wound mesh (a
// room or tank modelled from inside) outwards, and that interior stays a valid start.
#include <optional>

#include "core/geometry/mesh.hpp"

namespace sightline {

// The winding number at `p` as the file winds the surface (negated when build_mesh flipped it).
double file_winding_number(const Mesh& mesh, const Vec3& p);

// Throws ParameterError("start", ...) when the start is inside material as above.
void refuse_start_in_material(const Mesh& mesh, const Vec3& start);

}  // namespace sightline
