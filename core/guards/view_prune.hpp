#pragma once
// Fewer guards for photogrammetry coverage (core/guards/view_demand.hpp), the multi-view
// counterpart of redundancy pruning and of the merge step's drop into the slack: guards are
// tried from the one that met least demand when chosen (stable in guard order); one goes when
// every patch meeting the rule still meets it without it (prune), or, in a second pass, when
// the area meeting the rule stays at least `keep_area` without it (slack). The rule on a patch
// without guard g is decided from counts kept per patch (views, good pairs, good pairs with g),
// so a test costs the patch's view count, not its square.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/geometry/patches.hpp"
#include "core/guards/view_demand.hpp"

namespace sightline {

struct Guard;  // core/guards/guard_selection.hpp

struct ViewPruneStats {
  std::size_t pruned = 0;   // guards whose patches all kept the rule
  std::size_t dropped = 0;  // guards dropped into the slack above keep_area
};

// `guards` must have full visible sets (finish_guards); new_area orders the tries. keep_area
// <= 0 or prune_only: no slack pass. Removes the guards in place, keeping the others' order.
ViewPruneStats prune_view_guards(const PatchSet& patches, const MultiViewRule& rule,
                                 std::vector<Guard>& guards, double keep_area, bool prune,
                                 bool slack);

}  // namespace sightline
