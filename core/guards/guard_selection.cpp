#include "core/guards/guard_selection.hpp"

#include <algorithm>
#include <chrono>

#include "core/error.hpp"
#include "core/guards/open_id_set.hpp"
#include "core/parallel.hpp"
#include "core/guards/view_region.hpp"

namespace sightline {

const char* to_string(CoverageStatus status) {
  switch (status) {
    case CoverageStatus::Complete: return "complete";
    case CoverageStatus::Partial: return "partial";
    case CoverageStatus::TimeLimit: return "time_limit";
    case CoverageStatus::MaxGuards: return "max_guards";
  }
  return "unknown";
}

void GuardOptions::validate() const {
  if (!(coverage_target > 0.0) || coverage_target > 1.0) {
    throw ParameterError("--coverage", "must be in (0, 1]");
  }
  if (candidates == 0) throw ParameterError("--candidates", "must be at least 1");
  if (draws_per_candidate == 0) throw ParameterError("draws_per_candidate", "must be at least 1");
  if (max_guards == 0) throw ParameterError("--max-guards", "must be at least 1");
  if (std::isnan(time_limit_s) || !(time_limit_s > 0.0)) {
    throw ParameterError("--time-limit", "must be a positive number of seconds");
  }
}

namespace {

// Purposes for Rng::for_item, so streams never collide.
enum Purpose : std::uint64_t { kPickPatch = 1, kCandidate = 2 };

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

// Coverage, seen and new areas from the guards' visible sets; unreachable patches that some
// guard sees are cleared.
static void recompute_coverage(const PatchSet& set, GuardResult& result) {
  const auto& patches = set.patches;
  const std::size_t n = patches.size();
  result.covered.assign(n, 0);
  result.covered_area = 0.0;
  for (auto& g : result.guards) {
    g.new_area = 0.0;
    g.seen_area = 0.0;
    for (auto id : g.seen) {
      g.seen_area += patches[id].area;
      if (!result.covered[id]) {
        result.covered[id] = 1;
        g.new_area += patches[id].area;
      }
    }
    result.covered_area += g.new_area;
  }
  result.unreachable.resize(n, 0);
  result.unreachable_area = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (result.covered[i]) result.unreachable[i] = 0;
    if (result.unreachable[i]) result.unreachable_area += patches[i].area;
  }
  result.total_area = set.total_area;
}

void finish_guards(const VisibilityKernel& kernel, bool prune, GuardResult& result) {
  const auto& patches = kernel.patches().patches;
  const std::size_t n = patches.size();
  {
    std::vector<Vec3> positions;
    for (const auto& g : result.guards) positions.push_back(g.position);
    auto sets = kernel.visible_from_each(positions);
    for (std::size_t g = 0; g < sets.size(); ++g) result.guards[g].seen = std::move(sets[g]);
  }
  std::vector<std::uint32_t> count(n, 0);
  for (const auto& g : result.guards)
    for (auto id : g.seen) ++count[id];

  if (prune && result.guards.size() > 1) {
    // Try the guards that add least first; a guard goes when everything it sees stays seen.
    std::vector<std::size_t> order(result.guards.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return result.guards[a].new_area < result.guards[b].new_area;
    });
    std::vector<std::uint8_t> keep(result.guards.size(), 1);
    for (std::size_t g : order) {
      const auto& seen = result.guards[g].seen;
      const bool redundant =
          std::all_of(seen.begin(), seen.end(), [&](std::uint32_t id) { return count[id] >= 2; });
      if (!redundant) continue;
      keep[g] = 0;
      for (auto id : seen) --count[id];
      ++result.pruned;
    }
    std::vector<Guard> kept;
    for (std::size_t g = 0; g < result.guards.size(); ++g) {
      if (keep[g]) kept.push_back(std::move(result.guards[g]));
    }
    result.guards = std::move(kept);
  }

  recompute_coverage(kernel.patches(), result);
}

std::vector<Guard> drop_guards(const PatchSet& patches, std::span<const std::uint32_t> indices,
                               GuardResult& result) {
  std::vector<Guard> removed, kept;
  std::size_t next = 0;
  for (std::size_t g = 0; g < result.guards.size(); ++g) {
    if (next < indices.size() && indices[next] == g) {
      removed.push_back(std::move(result.guards[g]));
      ++next;
    } else {
      kept.push_back(std::move(result.guards[g]));
    }
  }
  result.guards = std::move(kept);
  const std::vector<std::uint8_t> was_covered = result.covered;
  recompute_coverage(patches, result);
  for (std::size_t i = 0; i < was_covered.size(); ++i) {
    if (was_covered[i] && !result.covered[i]) {
      result.unreachable[i] = 1;
      result.unreachable_area += patches.patches[i].area;
    }
  }
  return removed;
}

GuardResult select_guards(const VisibilityKernel& kernel, const FreeSpace& space,
                          const GuardOptions& options, const GuardProgressCallback& progress) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const auto& patches = kernel.patches().patches;
  const std::size_t n = patches.size();
  GuardResult result;
  result.total_area = kernel.patches().total_area;
  result.unreachable.assign(n, 0);
  PatchMask guarded(n);
  OpenIdSet open(n);
  double covered = 0.0, unreachable = 0.0;

  const std::size_t k = options.candidates;
  const std::size_t max_draws = k * options.draws_per_candidate;
  std::vector<Vec3> cands(max_draws);
  std::vector<std::uint8_t> valid(max_draws);
  std::vector<std::vector<std::uint32_t>> seen(k);

  result.status = CoverageStatus::Complete;
  for (std::uint64_t round = 0;; ++round) {
    const double reachable = result.total_area - unreachable;
    if (covered >= options.coverage_target * reachable * (1.0 - 1e-12) || open.empty()) break;
    if (result.guards.size() >= options.max_guards) {
      result.status = CoverageStatus::MaxGuards;
      break;
    }
    if (elapsed() > options.time_limit_s) {
      result.status = CoverageStatus::TimeLimit;
      break;
    }
    ++result.rounds;
    Rng pick = Rng::for_item(options.seed, kPickPatch, round);
    const std::uint32_t p = open.at(pick.below(open.size()));

    // Draw in parallel, k at a time until k are valid: draw i uses its own stream, so the
    // accepted set (the first k valid draws by index) does not depend on the thread count.
    std::vector<Vec3> chosen;
    for (std::size_t b = 0; b < max_draws && chosen.size() < k; b += k) {
      const std::size_t m = std::min(k, max_draws - b);
      parallel_for(m, [&](std::size_t j) {
        Rng rng = Rng::for_item(options.seed, hash_combine(kCandidate, round), b + j);
        valid[b + j] = draw_candidate(kernel, space, p, options.sampling, rng, cands[b + j]);
      });
      result.draws += m;
      for (std::size_t j = 0; j < m && chosen.size() < k; ++j)
        if (valid[b + j]) chosen.push_back(cands[b + j]);
    }

    if (chosen.empty()) {
      result.unreachable[p] = 1;
      unreachable += patches[p].area;
      open.remove(p);
      continue;
    }
    // Lazy scoring: the unguarded area passing range and incidence bounds a candidate's score
    // from above, so candidates are scored in decreasing bound order and rays are cast only
    // while a bound can still beat the best exact score. Same winner as scoring them all:
    // the highest score, ties to the lowest index.
    const std::size_t nc = chosen.size();
    std::vector<std::vector<std::uint32_t>> culled(nc);
    std::vector<double> bound(nc, 0.0);
    parallel_for(nc, [&](std::size_t c) {
      kernel.candidates_from(chosen[c], culled[c], &guarded);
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
      if (!std::binary_search(culled[c].begin(), culled[c].end(), p)) continue;
      kernel.unoccluded_from(chosen[c], culled[c], seen[c]);
      result.rays += culled[c].size();
      ++result.candidates_scored;
      if (!std::binary_search(seen[c].begin(), seen[c].end(), p)) continue;  // round-off
      double a = 0.0;
      for (auto id : seen[c]) a += patches[id].area;
      if (a > best_score || (a == best_score && c < best)) best_score = a, best = c;
    }
    if (best == nc) {
      result.unreachable[p] = 1;
      unreachable += patches[p].area;
      open.remove(p);
      continue;
    }
    Guard g;
    g.position = chosen[best];
    g.new_area = best_score;
    for (auto id : seen[best]) {
      guarded.set(id);
      covered += patches[id].area;
      if (result.unreachable[id]) {  // seen after all: it was reachable
        result.unreachable[id] = 0;
        unreachable -= patches[id].area;
      }
      open.remove(id);
    }
    result.guards.push_back(std::move(g));
    if (progress) progress({result.guards.size(), covered, result.total_area - unreachable, elapsed()});
  }

  const CoverageStatus stop = result.status;
  finish_guards(kernel, options.prune, result);
  if (stop == CoverageStatus::Complete && result.fraction() < options.coverage_target * (1 - 1e-12)) {
    result.status = CoverageStatus::Partial;
  }
  return result;
}

}  // namespace sightline
