#pragma once
// Up-front classification of surface that no reachable viewpoint can see, so the guard loop
// does not spend a few hundred failed draws per such patch, one patch per round.
//
// A patch is classified unreachable when none of `rays` view rays spread over its sensor cone
// (range, incidence, occlusion: view_ray_span) passes through a reachable voxel. The rays
// are a random sample of the cone, so a patch seen only through an opening narrower than
// their spacing may be classified unreachable; the loop clears the mark if some guard sees it
// after all, so the classification only decides which patches are picked as round targets.
#include <cstdint>
#include <limits>
#include <limits>
#include <vector>

#include "core/free_space/free_space.hpp"
#include "core/geometry/visibility.hpp"
#include "core/stop_condition.hpp"

namespace sightline {

// Per patch: 1 when no ray finds usable space; empty (none known) when every free voxel is
// reachable and every patch lies in the workspace. Parallel; deterministic for a seed (ray j of
// patch i comes from Rng::for_item(seed, purpose, i)). Without a ReachableSpace every patch
// with any usable ray counts as reachable. Patches not reached before `stop` expires stay 0 (the
// loop handles them as before), so the pass cannot eat a run's time limit.
std::vector<std::uint8_t> classify_unreachable_patches(const VisibilityKernel& kernel,
                                                       const FreeSpace& space, std::uint64_t seed,
                                                       std::size_t rays = 64,
                                                       const StopCondition& stop = {});

}  // namespace sightline
