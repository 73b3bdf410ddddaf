#pragma once
// The free-space setup the planner and the coverage audit share, so both look for viewpoints
// in the same space: the reachable voxels' options, and the objects turned to face the space
// the robot can reach.
#include <optional>
#include <string>

#include "core/free_space/reachable_space.hpp"
#include "core/geometry/mesh.hpp"
#include "core/geometry/patches.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/sensor.hpp"

namespace sightline {

// Default clearance: a quarter of the patch size, so guards and paths never graze surfaces
// while passages a few patches wide stay open.
inline double default_clearance(double patch_size) { return 0.25 * patch_size; }

// Reachable-space options for viewpoints `clearance` metres from the surface of `mesh`, seen
// with `sensor` on patches of `patch_size` metres: the fallback voxel side is
// default_clearance(patch_size), and with a finite range the voxels cover only the model's box
// grown by the range (beyond it a viewpoint sees nothing and no surface is near; 5% and two
// clearances of slack). The other options keep their defaults.
ReachableOptions reachable_options(const Mesh& mesh, const SensorConstraints& sensor,
                                   double clearance, double patch_size);

// One-sided inspection sees a surface from its front only: objects wound away from where the
// robot can be (an inward-wound scan, a tank seen from inside) are turned to face it
// (core/free_space/facing.hpp), probed at `patches`. Returns the turned mesh, with the normals
// of `patches` flipped to match and `warning` saying which objects turned; nullopt (and
// `warning` untouched) when every object faces the reachable space. `caster` is built on `mesh`.
std::optional<Mesh> face_reachable_space(const Mesh& mesh, const RayCaster& caster,
                                         PatchSet& patches, const ReachableSpace& reachable,
                                         std::string& warning);

}  // namespace sightline
