#include "core/guards/surface_workspace.hpp"

#include <algorithm>

#include "core/camera/orientation_choice.hpp"
#include "core/camera/view_bound.hpp"
#include "core/geometry/ray_box.hpp"
#include "core/guards/score_estimate.hpp"
#include "core/guards/view_ray_steps.hpp"
#include "core/guards/view_region.hpp"
#include "core/parallel.hpp"

namespace sightline {
ViewRegion candidate_view_region(const VisibilityKernel& kernel, const FreeSpace& space,
                                 std::uint32_t patch_id) {
  const Patch& patch = kernel.patches().patches[patch_id];
  const Aabb& box = space.workspace();
  // No point of the box is farther from the patch than its farthest corner.
  const double far = ((patch.centre - box.centre()).cwiseAbs() + 0.5 * box.extent()).norm();
  return view_region(patch, kernel.constraints(), std::max(far, 1e-9));
}

bool view_ray_extent(const ViewRegion& region, const VisibilityKernel& kernel,
                     const FreeSpace& space, std::uint32_t patch_id, const Vec3& d, Vec3& origin,
                     double& lo, double& hi) {
  const Patch& patch = kernel.patches().patches[patch_id];
  const double eps = kernel.caster().surface_epsilon();
  origin = patch.centre + (d.dot(patch.normal) >= 0 ? eps : -eps) * patch.normal;
  lo = std::max(region.r_min, space.clearance() + eps);
  hi = region.r_max;
  // The patch may lie outside the workspace (a flight band above it): clip at entry and exit.
  return clip_ray_to_box(space.workspace(), origin, d, lo, hi) && hi > lo;
}

bool clip_view_ray_at_hit(const VisibilityKernel& kernel, const FreeSpace& space,
                          const Vec3& origin, const Vec3& d, double lo, double& hi) {
  // The first surface met occludes everything beyond it, inside the box or not.
  const Hit hit = kernel.caster().first_hit({origin, d, 0.0, hi});
  if (hit.hit()) hi = std::min(hi, hit.distance - space.clearance() - kernel.caster().surface_epsilon());
  return hi > lo;
}

double view_ray_reach(const VisibilityKernel& kernel, const FreeSpace& space, double lo,
                      double hi) {
  return std::min(hi, lo + space.clearance() + kernel.caster().surface_epsilon());
}

bool view_ray_span(const VisibilityKernel& kernel, const FreeSpace& space, std::uint32_t patch_id,
                   const Vec3& d, Vec3& origin, double& lo, double& hi) {
  const ViewRegion region = candidate_view_region(kernel, space, patch_id);
  return view_ray_extent(region, kernel, space, patch_id, d, origin, lo, hi) &&
         clip_view_ray_at_hit(kernel, space, origin, d, lo, hi);
}

bool draw_candidate(const VisibilityKernel& kernel, const FreeSpace& space,
                    std::uint32_t patch_id, CandidateSampling sampling, Rng& rng, Vec3& out) {
  const ViewRegion region = candidate_view_region(kernel, space, patch_id);
  if (sampling == CandidateSampling::Rejection) {
    const Vec3 c = sample_view_point(region, rng);
    if (!space.is_free(c) || !kernel.sees(c, patch_id)) return false;
    out = c;
    return true;
  }
  const Vec3 d = sample_view_direction(region, rng);
  Vec3 origin;
  double lo, hi;
  if (!view_ray_span(kernel, space, patch_id, d, origin, lo, hi)) return false;
  // Volume-uniform on the span; rejecting points outside reachable space keeps it uniform on
  // the reachable part, at O(1) per draw (no voxel walk).
  const Vec3 c = origin + sample_volume_radius(lo, hi, rng) * d;
  if (!space.is_free(c) || !kernel.within_constraints(patch_id, c)) return false;
  out = c;
  return true;
}

SurfaceWorkspace::SurfaceWorkspace(const VisibilityKernel& kernel, const FreeSpace& space,
                                   CandidateSampling sampling, CandidateScoring scoring,
                                   std::uint64_t seed, const CameraModel* camera)
    : kernel_(kernel),
      space_(space),
      sampling_(sampling),
      scoring_(scoring),
      seed_(seed),
      camera_(camera) {
  area_.reserve(kernel.patches().count());
  for (const auto& p : kernel.patches().patches) area_.push_back(p.area);
}

bool SurfaceWorkspace::draw(std::uint32_t target, Rng& rng, Pose& out) const {
  if (!draw_candidate(kernel_, space_, target, sampling_, rng, out.position)) return false;
  if (accept_ && !accept_(out.position)) return false;
  return !camera_ ||
         can_view(*camera_, kernel_.patches().patches[target].centre - out.position);
}

namespace {

// Streams of the estimates' samples, one family per kind of choice.
constexpr std::uint64_t kSingleViewSalt = 0xe571'3a7eull;
constexpr std::uint64_t kDemandSalt = 0x3a17'71e3ull;

// The weights of `sub` (an ascending subset of `ids`) from `weight` (aligned with ids).
void subset_weights(std::span<const std::uint32_t> ids, std::span<const double> weight,
                    std::span<const std::uint32_t> sub, std::vector<double>& out) {
  out.clear();
  std::size_t i = 0;
  for (auto id : sub) {
    while (ids[i] != id) ++i;
    out.push_back(weight[i]);
  }
}

}  // namespace

SurfaceWorkspace::Reach SurfaceWorkspace::reach(std::span<const Pose> poses, std::uint32_t target,
                                                const PatchMask& settled,
                                                const ViewDemand* demand) const {
  const std::size_t nc = poses.size();
  Reach r;
  r.ids.resize(nc);
  r.bound.assign(nc, 0.0);
  if (demand) r.weight.resize(nc);
  // With a camera, only patches within the view spread of the target can be in a frustum that
  // holds it: the rest are dropped before bounds and rays (the choice is the same).
  const double spread = camera_ ? camera_->view_spread_rad() : kPi;
  const double cos_spread = std::cos(std::min(spread, kPi)) - 1e-9;
  const auto& patches = kernel_.patches().patches;
  const double units = demand ? static_cast<double>(demand->rule().units()) : 1.0;
  parallel_for(nc, [&](std::size_t c) {
    const Vec3& v = poses[c].position;
    auto& ids = r.ids[c];
    kernel_.candidates_from(v, ids, &settled);
    if (camera_ && spread < kPi) {
      const Vec3 to_target = (patches[target].centre - v).normalized();
      std::erase_if(ids, [&](std::uint32_t id) {
        const Vec3 d = patches[id].centre - v;
        return d.dot(to_target) < cos_spread * d.norm();
      });
    }
    double a = 0.0;
    if (!demand) {
      for (auto id : ids) a += area_[id];
    } else {
      // The units a view adds need no rays: patches it would add nothing to go now.
      auto& weight = r.weight[c];
      std::size_t kept = 0;
      for (auto id : ids) {
        const std::size_t g = demand->gain(id, v);
        if (g == 0) continue;
        ids[kept++] = id;
        weight.push_back(area_[id] * static_cast<double>(g) / units);
        a += weight.back();
      }
      ids.resize(kept);
    }
    r.bound[c] = a;
  });
  return r;
}

void SurfaceWorkspace::Reach::weights(std::size_t c, std::span<const std::uint32_t> sub,
                                      const std::vector<double>& area,
                                      std::vector<double>& out) const {
  if (weight.empty()) {
    out.clear();
    for (auto id : sub) out.push_back(area[id]);
  } else {
    subset_weights(ids[c], weight[c], sub, out);
  }
}

std::size_t SurfaceWorkspace::choose(std::span<Pose> poses, std::uint32_t target,
                                     const PatchMask& guarded, std::vector<std::uint32_t>& seen,
                                     double& score, LoopCounters& counters) const {
  Reach r = reach(poses, target, guarded, nullptr);
  return choose_from(poses, target, r, kSingleViewSalt, seen, score, counters);
}

std::size_t SurfaceWorkspace::choose_for_demand(std::span<Pose> poses, std::uint32_t target,
                                                const PatchMask& met, const ViewDemand& demand,
                                                std::vector<std::uint32_t>& seen, double& score,
                                                LoopCounters& counters) const {
  const std::size_t nc = poses.size();
  Reach r = reach(poses, target, met, &demand);
  const std::size_t best = choose_from(poses, target, r, kDemandSalt, seen, score, counters);
  if (best >= nc || !(score > 0.0)) return nc;
  // Every view counts later (a pair may form with it): the winner's whole visible set among
  // the patches not met, not only those it adds to now.
  std::size_t rays = 0;
  if (camera_) {
    kernel_.visible_from(Frustum({poses[best].position, poses[best].view}, *camera_), seen, &met,
                         &rays);
  } else {
    kernel_.visible_from(poses[best].position, seen, &met, &rays);
  }
  counters.tests += rays;
  return best;
}

std::size_t SurfaceWorkspace::choose_from(std::span<Pose> poses, std::uint32_t target, Reach& r,
                                          std::uint64_t salt, std::vector<std::uint32_t>& seen,
                                          double& score, LoopCounters& counters) const {
  const std::size_t nc = poses.size();
  std::vector<double> scores(record_ ? nc : 0, 0.0);
  std::vector<std::uint8_t> posed(nc, 0);  // a camera orientation was chosen for it
  const std::size_t best =
      camera_ || scoring_ == CandidateScoring::Exact
          ? choose_exact(poses, target, r, seen, score, counters, scores, posed)
          : choose_estimated(poses, target, r, salt, seen, score, counters, scores);
  record(poses, scores);
  if (pool_) {
    const auto& patches = kernel_.patches().patches;
    for (std::size_t c = 0; c < nc; ++c) {
      if (camera_ && !posed[c])
        poses[c].view =
            orientation_grid(*camera_, patches[target].centre - poses[c].position).front();
      pool_->push_back(poses[c]);
    }
  }
  return best;
}

std::size_t SurfaceWorkspace::choose_estimated(std::span<Pose> poses, std::uint32_t target,
                                               Reach& r, std::uint64_t salt,
                                               std::vector<std::uint32_t>& seen, double& score,
                                               LoopCounters& counters,
                                               std::vector<double>& scores) const {
  const std::size_t nc = poses.size();
  // Candidates that can add to the target, in decreasing bound order (ties to the lower index).
  std::vector<std::size_t> order;
  for (std::size_t c = 0; c < nc; ++c)
    if (std::binary_search(r.ids[c].begin(), r.ids[c].end(), target)) order.push_back(c);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return r.bound[a] > r.bound[b] || (r.bound[a] == r.bound[b] && a < b);
  });
  std::vector<AreaEstimate> est(nc);
  std::vector<std::vector<std::uint32_t>> exact(nc);
  std::vector<std::uint8_t> estimated(nc, 0);
  auto estimate = [&](std::span<const std::size_t> which) {
    parallel_for(which.size(), [&](std::size_t i) {
      const std::size_t c = which[i];
      // Streams keyed by (seed, target, candidate): no two rounds share a target.
      Rng rng = Rng::for_item(hash_combine(seed_, salt), target, c);
      est[c] = r.weight.empty()
                   ? estimate_seen_area(kernel_, poses[c].position, r.ids[c], area_, r.bound[c],
                                        kEstimateSamples, rng, &exact[c])
                   : estimate_seen_weight(kernel_, poses[c].position, r.ids[c], r.weight[c],
                                          r.bound[c], kEstimateSamples, rng, &exact[c]);
      estimated[c] = 1;
    });
    for (std::size_t c : which) counters.tests += est[c].rays;
  };
  // Wave 1: the few largest bounds (the likely winners). Wave 2: every other candidate whose
  // bound still beats the best lower confidence limit; the rest cannot win (score <= bound).
  const std::size_t first = std::min<std::size_t>(order.size(), 4);
  estimate(std::span<const std::size_t>(order.data(), first));
  double floor = 0.0;
  for (std::size_t i = 0; i < first; ++i)
    floor = std::max(floor, est[order[i]].value - 2.0 * est[order[i]].sigma);
  std::vector<std::size_t> rest;
  for (std::size_t i = first; i < order.size(); ++i)
    if (r.bound[order[i]] >= floor) rest.push_back(order[i]);
  estimate(rest);

  // Rank by estimate (ties to the lower index); verify the best and the close calls.
  std::vector<std::size_t> ranked;
  for (std::size_t c : order)
    if (estimated[c]) ranked.push_back(c);
  std::sort(ranked.begin(), ranked.end(), [&](std::size_t a, std::size_t b) {
    return est[a].value > est[b].value || (est[a].value == est[b].value && a < b);
  });
  std::size_t best = nc;
  double best_score = -1.0;
  std::size_t verified = 0;
  std::vector<std::uint32_t> visible;
  std::vector<double> w;
  for (std::size_t c : ranked) {
    // Past the first verified, c is cast only if one standard error above its estimate beats
    // the best exact score (a close call), at most three in all: a full exact set costs as
    // much as tens of estimates at full range.
    if (best < nc &&
        (verified >= 3 || est[c].value + est[c].sigma <= best_score || r.bound[c] < best_score))
      break;
    if (est[c].exact) {
      visible = std::move(exact[c]);
    } else {
      kernel_.unoccluded_from(poses[c].position, r.ids[c], visible);
      counters.tests += r.ids[c].size();
    }
    ++counters.candidates_scored;
    ++verified;
    if (!std::binary_search(visible.begin(), visible.end(), target)) continue;  // round-off
    r.weights(c, visible, area_, w);
    double a = 0.0;
    for (double x : w) a += x;
    if (a > best_score || (a == best_score && c < best)) {
      best_score = a, best = c;
      seen.swap(visible);
    }
  }
  if (best < nc) score = best_score;
  if (!scores.empty()) {
    for (std::size_t c = 0; c < nc; ++c)
      if (estimated[c]) scores[c] = est[c].value;
    if (best < nc) scores[best] = best_score;
  }
  return best;
}

void SurfaceWorkspace::record(std::span<const Pose> cands, std::span<const double> scores) const {
  if (!record_) return;
  const std::uint32_t round = record_->empty() ? 0 : record_->back().round + 1;
  for (std::size_t c = 0; c < cands.size(); ++c)
    record_->push_back({cands[c].position, round, scores[c]});
}

std::size_t SurfaceWorkspace::choose_exact(std::span<Pose> cands, std::uint32_t target, Reach& r,
                                           std::vector<std::uint32_t>& seen, double& score,
                                           LoopCounters& counters, std::vector<double>& scores,
                                           std::vector<std::uint8_t>& posed) const {
  const std::size_t nc = cands.size();
  const auto& patches = kernel_.patches().patches;
  std::vector<std::vector<std::uint32_t>> visible(nc);
  std::vector<std::size_t> order(nc);
  for (std::size_t c = 0; c < nc; ++c) order[c] = c;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return r.bound[a] > r.bound[b] || (r.bound[a] == r.bound[b] && a < b);
  });
  std::size_t best = nc;
  double best_score = -1.0;
  std::vector<Vec3> offsets;
  std::vector<double> areas, w;
  for (std::size_t c : order) {
    const double bound = r.bound[c];
    if (best < nc && (bound < best_score || (bound == best_score && c > best))) continue;
    if (!std::binary_search(r.ids[c].begin(), r.ids[c].end(), target)) continue;
    const Vec3& v = cands[c].position;
    if (camera_ && best < nc) {
      // A camera holds far less than all of its cull set in view: a tighter bound (no rays),
      // taken only for the candidates the loose one cannot rule out.
      patch_offsets(kernel_.patches(), v, r.ids[c], offsets, areas);
      const double tight = best_orientation_bound(
          *camera_, patches[target].centre - v, offsets,
          r.weight.empty() ? std::span<const double>(areas) : std::span<const double>(r.weight[c]));
      if (tight < best_score || (tight == best_score && c > best)) continue;
    }
    auto& vis = visible[c];
    kernel_.unoccluded_from(v, r.ids[c], vis);
    counters.tests += r.ids[c].size();
    ++counters.candidates_scored;
    if (!std::binary_search(vis.begin(), vis.end(), target)) continue;  // round-off
    r.weights(c, vis, area_, w);
    double a = 0.0;
    if (camera_) {
      // The orientation that holds the most weight of what it sees in every direction
      // (occlusion does not depend on where the camera looks); it keeps what that frustum holds.
      patch_offsets(kernel_.patches(), v, vis, offsets, areas);
      const auto view = best_orientation(*camera_, patches[target].centre - v, offsets, w);
      if (!view) continue;
      cands[c].view = *view;
      posed[c] = 1;
      const Frustum frustum({v, *view}, *camera_);
      std::size_t kept = 0;
      for (std::size_t i = 0; i < vis.size(); ++i) {
        if (!frustum.contains_offset(offsets[i])) continue;
        a += w[i];
        vis[kept++] = vis[i];
      }
      vis.resize(kept);
    } else {
      for (double x : w) a += x;
    }
    if (!scores.empty()) scores[c] = a;
    if (a > best_score || (a == best_score && c < best)) best_score = a, best = c;
  }
  if (best < nc) {
    seen = std::move(visible[best]);
    score = best_score;
  }
  return best;
}

}  // namespace sightline
