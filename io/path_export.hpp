#pragma once
// The inspection path as files: CSV (x,y,z,is_guard,guard_id), PLY (vertices joined by edges)
// and glTF 2.0 (one LINE_STRIP primitive, metres). Sightline's frame is taken as z-up, as most
// CAD exports are; glTF is y-up, so its points are (x, z, -y).
// With a camera: path.csv gains yaw_deg,pitch_deg (on guard rows); path.ply gains one short
// view line per guard (an extra vertex, guard_id -2, along the view direction, and an edge to
// it); path.gltf gains one perspective camera node per guard, named "guard N".
#include <string>

#include "core/planner.hpp"

namespace sightline::io {

std::string path_to_csv(const Plan& plan);
std::string path_to_ply(const Plan& plan);
std::string path_to_gltf(const Plan& plan);

}  // namespace sightline::io
