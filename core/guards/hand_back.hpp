#pragma once
// A dropped guard gives its surface back: when no path reaches some guards, the patches only
// they saw return to the covering loop for other candidates, restricted to points a path does
// reach, instead of becoming unreachable.
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "core/guards/guard_selection.hpp"

namespace sightline {

// Removes the guards `dropped` (indices into result.guards, ascending) and appends them to
// `removed`; then, when some patch only they saw is left, runs the loop again on the patches no
// kept guard sees (those the first loop gave up on, result.unreachable, excepted) with
// candidates that also pass `accept` (thread-safe), to the same coverage target, with `improve`
// but no re-solve. The new guards join the kept ones (full visible sets, pruning if
// improve.prune, and coverage recomputed). Patches no accepted candidate sees stay
// unreachable. Returns the number of guards added (0: nothing regained). Deterministic for
// options.seed.
std::size_t hand_back_surface(const VisibilityKernel& kernel, const FreeSpace& space,
                              GuardOptions options, ImproveOptions improve,
                              std::span<const std::uint32_t> dropped,
                              const std::function<bool(const Vec3&)>& accept, GuardResult& result,
                              std::vector<Guard>& removed);

}  // namespace sightline
