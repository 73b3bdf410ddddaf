#include "core/guards/unreachable_patches.hpp"

#include "core/guards/surface_workspace.hpp"
#include "core/guards/view_ray_steps.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"

namespace sightline {

std::vector<std::uint8_t> classify_unreachable_patches(const VisibilityKernel& kernel,
                                                       const FreeSpace& space, std::uint64_t seed,
                                                       std::size_t rays,
                                                       const StopCondition& stop) {
  constexpr std::uint64_t kPurpose = 0x554e524541434855ull;  // "UNREACHU"
  const std::size_t n = kernel.patches().count();
  // Nothing to find when every free voxel is reachable and every patch lies in the workspace:
  // a patch is then unreachable only through occlusion, range or incidence, which the loop's
  // own failed draws find as before (and this pass would cost more than it saves).
  const ReachableSpace* reach = space.reachable();
  if (!reach || reach->all_free_reachable()) {
    bool inside = true;
    for (const auto& p : kernel.patches().patches) inside = inside && space.in_workspace(p.centre);
    if (inside) return {};
  }
  std::vector<std::uint8_t> out(n, 0);
  parallel_for(
      n,
      [&](std::size_t i) {
        if (stop.expired()) return;
        const auto id = static_cast<std::uint32_t>(i);
        const ViewRegion region = candidate_view_region(kernel, space, id);
        Rng rng = Rng::for_item(seed, kPurpose, i);
        std::vector<RayInterval> spans;
        Vec3 origin;
        double lo, hi;
        // Most patches succeed on the first ray or two; only unreachable ones pay for all of them.
        for (std::size_t r = 0; r < rays; ++r) {
          const Vec3 d = sample_view_direction(region, rng);
          if (!view_ray_extent(region, kernel, space, id, d, origin, lo, hi)) continue;
          // The span's nearest point reachable (or no voxels): the ray passes exactly when nothing
          // lies within view_ray_reach of the patch, a short occlusion test in place of the first
          // hit along the whole ray and the voxel walk (most patches end here, on the first ray).
          if (!reach || reach->contains(origin + lo * d)) {
            if (!kernel.caster().occluded(origin,
                                          origin + view_ray_reach(kernel, space, lo, hi) * d))
              return;
            continue;
          }
          if (!clip_view_ray_at_hit(kernel, space, origin, d, lo, hi)) continue;
          reach->reachable_intervals(origin, d, lo, hi, spans, true);
          if (!spans.empty()) return;
        }
        out[i] = 1;
      },
      16);
  return out;
}

}  // namespace sightline
