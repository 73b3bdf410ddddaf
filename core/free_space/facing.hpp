#pragma once
// Which way the surface faces, judged from where the robot can go. One-sided inspection sees a
// triangle only from its front (normal) side, so an object wound the wrong way round is never
// seen: an inward-wound scan inspected from outside (OFF/Wuson.off), a closed tank inspected
// from a start inside it (build_mesh turns closed meshes outwards).
//
// Per object, sampled patches are probed along +normal and -normal: a side is open when the
// ray meets reachable free space before it meets the surface again. An object with more area
// open only behind than only in front faces away from the robot: it is flipped. Objects open on
// both sides (a sheet in free space) or on neither (a crevice, a sealed part) are left alone, so
// a correctly wound model never changes.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/free_space/reachable_space.hpp"
#include "core/geometry/mesh.hpp"
#include "core/geometry/patches.hpp"
#include "core/geometry/ray_caster.hpp"

namespace sightline {

struct FacingVotes {
  // Per object: m^2 of probed patches open only in front, and only behind.
  std::vector<double> front, back;
  // Per object: 1 when it faces away from the reachable space (back > front).
  std::vector<std::uint8_t> away;
  std::size_t probes = 0;
  bool any_away() const;
};

// Probes at most max_probes patches (every k-th in the set's Morton order, so spread over the
// model); the caster must be built on `mesh`. Deterministic, parallel over probes.
FacingVotes facing_votes(const Mesh& mesh, const RayCaster& caster, const PatchSet& patches,
                         const ReachableSpace& space, std::size_t max_probes = 65'536);

// For the plan's warnings: which objects were flipped (up to three names), their area and why.
std::string describe_flips(const Mesh& mesh, const FacingVotes& votes);

// Reverses the winding and negates the normals of the triangles of the objects flagged in
// `objects` (indexed by object id), and the normals of their patches.
void flip_objects(std::span<const std::uint8_t> objects, Mesh& mesh, PatchSet& patches);

}  // namespace sightline
