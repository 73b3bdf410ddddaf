#pragma once
// Up-front classification of surface that no reachable viewpoint can see, so the guard loop
// does not spend a few hundred failed draws per such patch, one patch per round.
//
// A patch is classified unreachable when none of `rays` view rays spread over its sensor cone
// (range, incidence, occlusion: view_ray_span) passes through a reachable voxel. The rays
// are a random sample of the cone, so a patch seen only through an opening narrower than
// their spacing may be classified unreachable; the loop clears the mark if some guard sees it
// after all, so the classification only decides which patches are picked as round targets.
//
// Cost: a reachable patch almost always passes on its first ray, an unreachable one pays for
// all of them. So every patch gets the first kUnreachableFirstRays rays, and one that fails
// them gets the rest only when a patch that passed lies within 1.5 patch sizes with a normal
// within 60 degrees (the rim of unreachable surface, where a narrow opening may show it);
// deeper in unreachable surface (a sealed room's walls) the first rays decide. On the IFC
// house: 42k such patches, 48 rays each saved, 11 patches marked that all 64 rays would clear.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/free_space/free_space.hpp"
#include "core/geometry/visibility.hpp"
#include "core/stop_condition.hpp"

namespace sightline {

inline constexpr std::size_t kUnreachableFirstRays = 16;  // per patch, see above

// Per patch: 1 when no ray finds usable space; empty (none known) when every free voxel is
// reachable and every patch lies in the workspace. Parallel; deterministic for a seed (ray j of
// patch i comes from Rng::for_item(seed, purpose, i), in both passes). Without a ReachableSpace
// every patch with any usable ray counts as reachable. Patches not reached before `stop` expires
// stay 0 (the loop handles them as before), so the pass cannot eat a run's time limit.
std::vector<std::uint8_t> classify_unreachable_patches(const VisibilityKernel& kernel,
                                                       const FreeSpace& space, std::uint64_t seed,
                                                       std::size_t rays = 64,
                                                       const StopCondition& stop = {});

}  // namespace sightline
