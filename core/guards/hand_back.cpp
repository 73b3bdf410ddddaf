#include "core/guards/hand_back.hpp"

namespace sightline {

std::size_t hand_back_surface(const VisibilityKernel& kernel, const FreeSpace& space,
                              GuardOptions options, std::span<const std::uint32_t> dropped,
                              const std::function<bool(const Vec3&)>& accept,
                              GuardResult& result, std::vector<Guard>& removed) {
  if (dropped.empty()) return 0;
  const std::size_t n = kernel.patches().count();
  const std::vector<std::uint8_t> given_up = result.unreachable;  // before the drop marks more
  std::vector<Guard> gone = drop_guards(kernel.patches(), dropped, result);
  // The loop's targets: every patch no kept guard sees and the first loop did not give up on.
  // That is what the dropped guards saw, and also what the first loop's slack left open: its
  // target counted the dropped guards' surface as reachable, so without them the kept guards
  // can fall short of the target on what is left.
  options.known_unreachable.assign(n, 1);
  bool any = false;
  for (const Guard& g : gone) {
    for (auto id : g.seen) {
      if (!result.covered[id]) any = true;
    }
  }
  for (std::size_t id = 0; id < n && any; ++id)
    if (!result.covered[id] && !(id < given_up.size() && given_up[id]))
      options.known_unreachable[id] = 0;
  for (Guard& g : gone) removed.push_back(std::move(g));
  if (!any) return 0;
  options.accept = accept;
  options.classify_unreachable = false;
  options.resolve = false;
  GuardResult extra = select_guards(kernel, space, options);
  if (extra.guards.empty()) return 0;
  const std::size_t added = extra.guards.size();
  for (Guard& g : extra.guards) result.guards.push_back(std::move(g));
  finish_guards(kernel, options.prune, result, options.camera ? &*options.camera : nullptr);
  result.rounds += extra.rounds;
  result.draws += extra.draws;
  result.rays += extra.rays;
  result.candidates_scored += extra.candidates_scored;
  return added;
}

}  // namespace sightline
