#include "core/guards/unreachable_patches.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/guards/surface_workspace.hpp"
#include "core/guards/view_ray_steps.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"

namespace sightline {
namespace {

// Patches that passed, hashed by the cell of side `cell` holding their centre, for "does a
// passed patch lie near this one?".
class PassedPatches {
 public:
  PassedPatches(const PatchSet& set, const std::vector<std::uint8_t>& failed, double cell)
      : set_(set), cell_(cell) {
    for (std::size_t i = 0; i < set.patches.size(); ++i)
      if (!failed[i]) keyed_.emplace_back(key(cell_of(set.patches[i].centre)), i);
    std::sort(keyed_.begin(), keyed_.end());
  }
  // Some passed patch has its centre within `cell` of p's and its normal within 60 degrees.
  bool near(const Patch& p) const {
    const std::array<std::int64_t, 3> c = cell_of(p.centre);
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const std::uint64_t k = key({c[0] + dx, c[1] + dy, c[2] + dz});
          auto it =
              std::lower_bound(keyed_.begin(), keyed_.end(), std::make_pair(k, std::size_t{0}));
          for (; it != keyed_.end() && it->first == k; ++it) {
            const Patch& q = set_.patches[it->second];
            if ((q.centre - p.centre).squaredNorm() <= cell_ * cell_ &&
                q.normal.dot(p.normal) >= 0.5)
              return true;
          }
        }
    return false;
  }

 private:
  std::array<std::int64_t, 3> cell_of(const Vec3& x) const {
    return {static_cast<std::int64_t>(std::floor(x[0] / cell_)),
            static_cast<std::int64_t>(std::floor(x[1] / cell_)),
            static_cast<std::int64_t>(std::floor(x[2] / cell_))};
  }
  static std::uint64_t key(const std::array<std::int64_t, 3>& c) {
    std::uint64_t h = 0;
    for (std::int64_t v : c) h = hash_combine(h, static_cast<std::uint64_t>(v));
    return h;
  }
  const PatchSet& set_;
  double cell_;
  std::vector<std::pair<std::uint64_t, std::size_t>> keyed_;
};

}  // namespace

std::vector<std::uint8_t> classify_unreachable_patches(const VisibilityKernel& kernel,
                                                       const FreeSpace& space, std::uint64_t seed,
                                                       std::size_t rays,
                                                       const StopCondition& stop) {
  constexpr std::uint64_t kPurpose = 0x554e524541434855ull;  // "UNREACHU"
  const PatchSet& set = kernel.patches();
  const std::size_t n = set.count();
  // Nothing to find when every free voxel is reachable and every patch lies in the workspace:
  // a patch is then unreachable only through occlusion, range or incidence, which the loop's
  // own failed draws find as before (and this pass would cost more than it saves).
  const ReachableSpace* reach = space.reachable();
  if (!reach || reach->all_free_reachable()) {
    bool inside = true;
    for (const auto& p : set.patches) inside = inside && space.in_workspace(p.centre);
    if (inside) return {};
  }
  // Rays [first, last) of patch i, drawn from its own stream (the first `first` directions are
  // drawn again, unused, so ray j is the same in both passes): true when one finds usable space.
  auto passes = [&](std::size_t i, std::size_t first, std::size_t last) {
    const auto id = static_cast<std::uint32_t>(i);
    const ViewRegion region = candidate_view_region(kernel, space, id);
    Rng rng = Rng::for_item(seed, kPurpose, i);
    for (std::size_t r = 0; r < first; ++r) sample_view_direction(region, rng);
    std::vector<RayInterval> spans;
    Vec3 origin;
    double lo, hi;
    for (std::size_t r = first; r < last; ++r) {
      const Vec3 d = sample_view_direction(region, rng);
      if (!view_ray_extent(region, kernel, space, id, d, origin, lo, hi)) continue;
      // The span's nearest point reachable (or no voxels): the ray passes exactly when nothing
      // lies within view_ray_reach of the patch, a short occlusion test in place of the first
      // hit along the whole ray and the voxel walk (most patches end here, on the first ray).
      if (!reach || reach->contains(origin + lo * d)) {
        if (!kernel.caster().occluded(origin, origin + view_ray_reach(kernel, space, lo, hi) * d))
          return true;
        continue;
      }
      if (!clip_view_ray_at_hit(kernel, space, origin, d, lo, hi)) continue;
      reach->reachable_intervals(origin, d, lo, hi, spans, true);
      if (!spans.empty()) return true;
    }
    return false;
  };
  // Pass 1: the first rays of every patch (most patches that pass do so on their first ray).
  const std::size_t first = std::min(rays, kUnreachableFirstRays);
  std::vector<std::uint8_t> out(n, 0);
  parallel_for(
      n, [&](std::size_t i) { out[i] = !stop.expired() && !passes(i, 0, first); }, 16);
  if (first == rays || n == 0) return out;
  // Pass 2: the rest only where a patch that passed lies near (the rim of unreachable surface,
  // where an opening narrower than the first rays' spacing may show it).
  const double cell = set.patch_size > 0.0 ? 1.5 * set.patch_size : kInf;
  const PassedPatches passed(set, out, cell);
  std::vector<std::uint8_t> clear(n, 0);
  parallel_for(
      n,
      [&](std::size_t i) {
        if (!out[i] || !(std::isinf(cell) || passed.near(set.patches[i]))) return;
        // Not decided before the stop: left to the loop, as in pass 1.
        clear[i] = stop.expired() || passes(i, first, rays);
      },
      16);
  for (std::size_t i = 0; i < n; ++i)
    if (clear[i]) out[i] = 0;
  return out;
}

}  // namespace sightline
