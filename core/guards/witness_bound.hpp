#pragma once
// The witness lower bound on the number of guards: patches no two of which can be seen from a
// common viewpoint need one guard each. Disjointness is certified, not sampled: each patch's
// view region is enclosed in a convex set (the points within the patch's radius of its centre, moved
// anywhere inside the sensor cone up to the range, and kept inside the workspace box), and two
// patches count as disjoint only when a plane separates those sets (their support functions,
// evaluated exactly, prove it). Occlusion only shrinks true view regions, so the certificate
// holds with it; occlusion is used to choose the witnesses (patches few viewpoints see first:
// corners, pits, slot bottoms), not to certify them.
#include <cstdint>
#include <span>
#include <vector>

#include "core/geometry/mesh.hpp"
#include "core/geometry/patches.hpp"
#include "core/geometry/sensor.hpp"

namespace sightline {

struct WitnessOptions {
  std::size_t max_tested = 1'000;     // candidate patches examined, in the given order
  std::size_t max_witnesses = 1'000;
};

// Greedily grows a set of pairwise certified-disjoint patches from `order` (patch ids, tried
// first to last). Returns the witnesses: any set of viewpoints inside `workspace` that sees all
// of them has at least witnesses.size() members.
std::vector<std::uint32_t> witness_set(const Mesh& mesh, const PatchSet& patches,
                                       const SensorConstraints& sensor,
                                       const Aabb& workspace, std::span<const std::uint32_t> order,
                                       const WitnessOptions& options = {});

// True when a separating plane proves that no viewpoint in `workspace` sees both patches; each
// patch lies within its radius (ra, rb) of its centre.
bool view_regions_disjoint(const Patch& a, double ra, const Patch& b, double rb,
                           const SensorConstraints& sensor, const Aabb& workspace);

}  // namespace sightline
