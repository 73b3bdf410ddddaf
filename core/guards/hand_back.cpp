#include "core/guards/hand_back.hpp"

namespace sightline {

std::size_t hand_back_surface(const VisibilityKernel& kernel, const FreeSpace& space,
                              GuardOptions options, ImproveOptions improve,
                              std::span<const std::uint32_t> dropped,
                              const std::function<bool(const Vec3&)>& accept, GuardResult& result,
                              std::vector<Guard>& removed) {
  if (dropped.empty()) return 0;
  const std::size_t n = kernel.patches().count();
  const std::vector<std::uint8_t> given_up = result.unreachable;  // before the drop marks more
  std::vector<Guard> gone = drop_guards(kernel.patches(), dropped, result);
  // The loop's targets: every patch no kept guard sees and the first loop did not give up on.
  // That is what the dropped guards saw, and also what the first loop's slack left open: its
  // target counted the dropped guards' surface as reachable, so without them the kept guards
  // can fall short of the target on what is left.
  // With K >= 2 views per point "covered" is the rule's, and the kept guards' views count
  // towards the demand of what is left (prior views).
  const bool multiview = options.views.multiview();
  if (multiview) tally_guard_views(kernel.patches(), options.views, result);
  const std::vector<std::uint8_t>& covered = multiview ? result.views.met : result.covered;
  options.known_unreachable.assign(n, 1);
  bool any = false;
  for (const Guard& g : gone) {
    for (auto id : g.seen) {
      if (!covered[id]) any = true;
    }
  }
  for (std::size_t id = 0; id < n && any; ++id)
    if (!covered[id] && !(id < given_up.size() && given_up[id])) options.known_unreachable[id] = 0;
  options.prior_views.clear();
  if (multiview) {
    for (const Guard& g : result.guards) options.prior_views.push_back({g.position, g.seen});
  }
  for (Guard& g : gone) removed.push_back(std::move(g));
  if (!any) return 0;
  options.accept = accept;
  options.classify_unreachable = false;
  // The hand-back only tops up: no re-solve of its few guards, whether asked for by
  // `resolve` or by a runners-up pool.
  improve.resolve = false;
  improve.resolve_pool = 0;
  GuardResult extra = select_guards(kernel, space, options, improve);
  if (extra.guards.empty()) return 0;
  const std::size_t added = extra.guards.size();
  options.prior_views.clear();  // they point into result.guards, which grows now
  for (Guard& g : extra.guards) result.guards.push_back(std::move(g));
  const CameraModel* camera = options.camera ? &*options.camera : nullptr;
  if (multiview) {
    finish_guards(kernel, false, result, camera);
    if (improve.prune) {
      result.pruned +=
          prune_view_guards(kernel.patches(), options.views, result.guards, 0.0, true, false)
              .pruned;
      finish_guards(kernel, false, result, camera);
    }
    tally_guard_views(kernel.patches(), options.views, result);
  } else {
    finish_guards(kernel, improve.prune, result, camera);
  }
  result.rounds += extra.rounds;
  result.draws += extra.draws;
  result.rays += extra.rays;
  result.candidates_scored += extra.candidates_scored;
  return added;
}

}  // namespace sightline
