#include "core/free_space/prepare.hpp"

#include <cmath>

#include "core/free_space/facing.hpp"

namespace sightline {

ReachableOptions reachable_options(const Mesh& mesh, const SensorConstraints& sensor,
                                   double clearance, double patch_size) {
  ReachableOptions ro;
  ro.fallback_voxel_size = default_clearance(patch_size);
  if (std::isfinite(sensor.max_range)) {
    ro.region = mesh.bbox.grown(1.05 * sensor.max_range + 2.0 * clearance);
  }
  return ro;
}

std::optional<Mesh> face_reachable_space(const Mesh& mesh, const RayCaster& caster,
                                         PatchSet& patches, const ReachableSpace& reachable,
                                         std::string& warning) {
  const FacingVotes facing = facing_votes(mesh, caster, patches, reachable);
  if (!facing.any_away()) return std::nullopt;
  Mesh turned = mesh;
  flip_objects(facing.away, turned, patches);
  warning = describe_flips(mesh, facing);
  return turned;
}

}  // namespace sightline
