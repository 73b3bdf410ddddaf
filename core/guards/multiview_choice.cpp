// SurfaceWorkspace::choose_for_demand: the multi-view round's choice (declared in
// core/guards/surface_workspace.hpp), apart from the single-view choose() it mirrors.
#include <algorithm>
#include <cmath>

#include "core/camera/orientation_choice.hpp"
#include "core/camera/view_bound.hpp"
#include "core/guards/score_estimate.hpp"
#include "core/guards/surface_workspace.hpp"
#include "core/parallel.hpp"

namespace sightline {
namespace {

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

std::size_t SurfaceWorkspace::choose_for_demand(std::span<Pose> poses, std::uint32_t target,
                                                const PatchMask& met, const ViewDemand& demand,
                                                std::vector<std::uint32_t>& seen, double& score,
                                                LoopCounters& counters) const {
  const std::size_t nc = poses.size();
  const auto& patches = kernel_.patches().patches;
  const double units = static_cast<double>(demand.rule().units());
  const double spread = camera_ ? camera_->view_spread_rad() : kPi;
  const double cos_spread = std::cos(std::min(spread, kPi)) - 1e-9;
  // Per candidate: the patches it could add demand to (range, incidence, not met, units > 0;
  // with a camera within the view spread of the target) and their weights.
  std::vector<std::vector<std::uint32_t>> ids(nc);
  std::vector<std::vector<double>> weight(nc);
  std::vector<double> bound(nc, 0.0);
  std::vector<std::uint8_t> can_add(nc, 0);
  parallel_for(nc, [&](std::size_t c) {
    const Vec3& v = poses[c].position;
    thread_local std::vector<std::uint32_t> culled;
    kernel_.candidates_from(v, culled, &met);
    const Vec3 to_target = (patches[target].centre - v).normalized();
    for (auto id : culled) {
      if (camera_ && spread < kPi) {
        const Vec3 d = patches[id].centre - v;
        if (d.dot(to_target) < cos_spread * d.norm()) continue;
      }
      const std::size_t g = demand.gain(id, v);
      if (g == 0) continue;
      ids[c].push_back(id);
      weight[c].push_back(area_[id] * static_cast<double>(g) / units);
      bound[c] += weight[c].back();
    }
    can_add[c] = std::binary_search(ids[c].begin(), ids[c].end(), target);
  });
  std::vector<std::size_t> order;
  for (std::size_t c = 0; c < nc; ++c)
    if (can_add[c]) order.push_back(c);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return bound[a] > bound[b] || (bound[a] == bound[b] && a < b);
  });

  std::size_t best = nc;
  double best_score = -1.0;
  std::vector<std::uint32_t> visible;
  std::vector<double> w;
  std::vector<std::uint8_t> posed(nc, 0);  // a camera orientation was chosen for it
  auto record_pool = [&] {
    if (!pool_) return;
    for (std::size_t c = 0; c < nc; ++c) {
      if (camera_ && !posed[c])
        poses[c].view =
            orientation_grid(*camera_, patches[target].centre - poses[c].position).front();
      pool_->push_back(poses[c]);
    }
  };
  // The exact demand c meets (sets the camera's orientation); -1 when it misses the target.
  auto exact_score = [&](std::size_t c, const std::vector<std::uint32_t>& vis) -> double {
    if (!std::binary_search(vis.begin(), vis.end(), target)) return -1.0;  // round-off
    subset_weights(ids[c], weight[c], vis, w);
    double a = 0.0;
    if (!camera_) {
      for (double x : w) a += x;
      return a;
    }
    thread_local std::vector<Vec3> offsets;
    thread_local std::vector<double> area_weights;
    patch_offsets(kernel_.patches(), poses[c].position, vis, offsets, area_weights);
    const auto view =
        best_orientation(*camera_, patches[target].centre - poses[c].position, offsets, w);
    if (!view) return -1.0;
    poses[c].view = *view;
    posed[c] = 1;
    const Frustum frustum({poses[c].position, *view}, *camera_);
    for (std::size_t i = 0; i < vis.size(); ++i)
      if (frustum.contains_offset(offsets[i])) a += w[i];
    return a;
  };

  if (camera_ || scoring_ == CandidateScoring::Exact) {
    for (std::size_t c : order) {
      if (best < nc && bound[c] < best_score) continue;
      if (camera_ && best < nc) {
        thread_local std::vector<Vec3> offsets;
        thread_local std::vector<double> area_weights;
        patch_offsets(kernel_.patches(), poses[c].position, ids[c], offsets, area_weights);
        const double tight = best_orientation_bound(
            *camera_, patches[target].centre - poses[c].position, offsets, weight[c]);
        if (tight < best_score) continue;
      }
      kernel_.unoccluded_from(poses[c].position, ids[c], visible);
      counters.tests += ids[c].size();
      ++counters.candidates_scored;
      const double a = exact_score(c, visible);
      if (a > best_score) best_score = a, best = c;
    }
  } else {
    std::vector<AreaEstimate> est(nc);
    std::vector<std::vector<std::uint32_t>> exact(nc);
    std::vector<std::uint8_t> estimated(nc, 0);
    auto estimate = [&](std::span<const std::size_t> which) {
      parallel_for(which.size(), [&](std::size_t i) {
        const std::size_t c = which[i];
        Rng rng = Rng::for_item(hash_combine(seed_, 0x3a17'71e3ull), target, c);
        est[c] = estimate_seen_weight(kernel_, poses[c].position, ids[c], weight[c], bound[c],
                                      kEstimateSamples, rng, &exact[c]);
        estimated[c] = 1;
      });
      for (std::size_t c : which) counters.tests += est[c].rays;
    };
    // The waves and close calls of choose(): the largest bounds first, then every bound that
    // still beats the best lower confidence limit; verify the best estimate and up to two
    // close calls.
    const std::size_t first = std::min<std::size_t>(order.size(), 4);
    estimate(std::span<const std::size_t>(order.data(), first));
    double floor = 0.0;
    for (std::size_t i = 0; i < first; ++i)
      floor = std::max(floor, est[order[i]].value - 2.0 * est[order[i]].sigma);
    std::vector<std::size_t> rest;
    for (std::size_t i = first; i < order.size(); ++i)
      if (bound[order[i]] >= floor) rest.push_back(order[i]);
    estimate(rest);
    std::vector<std::size_t> ranked;
    for (std::size_t c : order)
      if (estimated[c]) ranked.push_back(c);
    std::sort(ranked.begin(), ranked.end(), [&](std::size_t a, std::size_t b) {
      return est[a].value > est[b].value || (est[a].value == est[b].value && a < b);
    });
    std::size_t verified = 0;
    for (std::size_t c : ranked) {
      if (best < nc &&
          (verified >= 3 || est[c].value + est[c].sigma <= best_score || bound[c] < best_score))
        break;
      if (est[c].exact) {
        visible = std::move(exact[c]);
      } else {
        kernel_.unoccluded_from(poses[c].position, ids[c], visible);
        counters.tests += ids[c].size();
      }
      ++counters.candidates_scored;
      ++verified;
      const double a = exact_score(c, visible);
      if (a > best_score || (a == best_score && c < best)) best_score = a, best = c;
    }
  }
  record_pool();
  if (best >= nc || !(best_score > 0.0)) return nc;
  score = best_score;
  // Every view counts later (a pair may form with it): the winner's whole visible set among
  // the patches not met.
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

}  // namespace sightline
