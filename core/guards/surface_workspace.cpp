#include "core/guards/surface_workspace.hpp"

#include <algorithm>

#include "core/guards/view_region.hpp"
#include "core/parallel.hpp"

namespace sightline {
namespace {

// Distance from p along unit d to the workspace box's boundary (p inside the box).
double exit_distance(const Aabb& box, const Vec3& p, const Vec3& d) {
  double t = kInf;
  for (int i = 0; i < 3; ++i) {
    if (d[i] > 0) t = std::min(t, (box.max[i] - p[i]) / d[i]);
    if (d[i] < 0) t = std::min(t, (box.min[i] - p[i]) / d[i]);
  }
  return std::max(0.0, t);
}

}  // namespace

bool draw_candidate(const VisibilityKernel& kernel, const FreeSpace& space,
                    std::uint32_t patch_id, CandidateSampling sampling, Rng& rng, Vec3& out) {
  const Patch& patch = kernel.patches().patches[patch_id];
  const Aabb& box = space.workspace();
  const double range_cap = box.diagonal();
  const ViewRegion region = view_region(patch, kernel.constraints(), range_cap);
  if (sampling == CandidateSampling::Rejection) {
    const Vec3 c = sample_view_point(region, rng);
    if (!space.is_free(c) || !kernel.sees(c, patch_id)) return false;
    out = c;
    return true;
  }
  const Vec3 d = sample_view_direction(region, rng);
  const double eps = kernel.caster().surface_epsilon();
  const Vec3 origin = patch.centre + (d.dot(patch.normal) >= 0 ? eps : -eps) * patch.normal;
  if (!box.contains(origin)) return false;
  double t_end = std::min(region.r_max, exit_distance(box, origin, d));
  const Hit hit = kernel.caster().first_hit({origin, d, 0.0, t_end});
  if (hit.hit()) t_end = std::min(t_end, hit.distance - space.clearance() - eps);
  const double t_start = std::max(region.r_min, space.clearance() + eps);
  if (!(t_end > t_start)) return false;
  const Vec3 c = origin + sample_volume_radius(t_start, t_end, rng) * d;
  if (!space.is_free(c) || !kernel.within_constraints(patch_id, c)) return false;
  out = c;
  return true;
}

std::size_t SurfaceWorkspace::choose(std::span<const Vec3> cands, std::uint32_t target,
                                     const PatchMask& guarded, std::vector<std::uint32_t>& seen,
                                     double& score, LoopCounters& counters) const {
  const auto& patches = kernel_.patches().patches;
  const std::size_t nc = cands.size();
  std::vector<std::vector<std::uint32_t>> culled(nc), visible(nc);
  std::vector<double> bound(nc, 0.0);
  parallel_for(nc, [&](std::size_t c) {
    kernel_.candidates_from(cands[c], culled[c], &guarded);
    double a = 0.0;
    for (auto id : culled[c]) a += patches[id].area;
    bound[c] = a;
  });
  std::vector<std::size_t> order(nc);
  for (std::size_t c = 0; c < nc; ++c) order[c] = c;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return bound[a] > bound[b] || (bound[a] == bound[b] && a < b);
  });
  std::size_t best = nc;
  double best_score = -1.0;
  for (std::size_t c : order) {
    if (best < nc && (bound[c] < best_score || (bound[c] == best_score && c > best))) continue;
    if (!std::binary_search(culled[c].begin(), culled[c].end(), target)) continue;
    kernel_.unoccluded_from(cands[c], culled[c], visible[c]);
    counters.tests += culled[c].size();
    ++counters.candidates_scored;
    if (!std::binary_search(visible[c].begin(), visible[c].end(), target)) continue;  // round-off
    double a = 0.0;
    for (auto id : visible[c]) a += patches[id].area;
    if (a > best_score || (a == best_score && c < best)) best_score = a, best = c;
  }
  if (best < nc) {
    seen = std::move(visible[best]);
    score = best_score;
  }
  return best;
}

}  // namespace sightline
