#include "core/geometry/start_in_material.hpp"

#include <cstdio>

#include "core/error.hpp"
#include "core/geometry/winding_number.hpp"

namespace sightline {

double file_winding_number(const Mesh& mesh, const Vec3& p) {
  const double w = WindingNumber(mesh).at(p);
  return mesh.orientation_flipped ? -w : w;
}

void refuse_start_in_material(const Mesh& mesh, const Vec3& start) {
  const double w = file_winding_number(mesh, start);
  if (!(w > 0.5)) return;
  char text[400];
  std::snprintf(text, sizeof text,
                "the start (%g, %g, %g) is inside material: the surface encloses it (winding "
                "number %.2f as the file winds it, normals pointing out of the solid). For the "
                "inside of a room or tank, wind its surface inwards (normals into the room) or "
                "use {two_sided}",
                start.x(), start.y(), start.z(), w);
  throw ParameterError("start", text);
}

}  // namespace sightline
