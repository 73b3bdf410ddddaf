#include "core/planar/guards.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "core/guards/open_id_set.hpp"
#include "core/parallel.hpp"

namespace sightline {

void PlanarGuardOptions::validate() const {
  if (!(coverage_target > 0.0) || coverage_target > 1.0)
    throw ParameterError("--coverage", "must be in (0, 1]");
  if (candidates == 0) throw ParameterError("--candidates", "must be at least 1");
  if (draws_per_candidate == 0) throw ParameterError("draws_per_candidate", "must be at least 1");
  if (max_guards == 0) throw ParameterError("--max-guards", "must be at least 1");
  if (std::isnan(time_limit_s) || !(time_limit_s > 0.0))
    throw ParameterError("--time-limit", "must be a positive number of seconds");
  if (!std::isfinite(clearance) || clearance < 0.0)
    throw ParameterError("--clearance", "must be a finite number of metres >= 0");
}

namespace {

// Purposes for Rng::for_item (distinct from the 3D planner's, though streams never meet).
enum Purpose : std::uint64_t { kPickPiece = 101, kCandidate = 102 };


}  // namespace

bool draw_planar_candidate(const PlanarVisibility& kernel, std::uint32_t id, double clearance,
                           Rng& rng, Vec2& out) {
  const PlanarPiece& piece = kernel.pieces().pieces[id];
  const PlanarScene& scene = kernel.scene();
  const SensorConstraints& sc = kernel.constraints();
  // Direction: uniform angle inside the incidence wedge (a disc sector has area uniform in
  // angle), strictly inside at 90 degrees so the view is never grazing.
  const double half = deg_to_rad(sc.max_incidence_deg) * (sc.max_incidence_deg >= 90.0 ? 0.999 : 1.0);
  const double phi = rng.uniform(-half, half);
  const Vec2 n = piece.normal;
  const Vec2 t(n.y(), -n.x());
  const Vec2 d = std::cos(phi) * n + std::sin(phi) * t;
  const double diag = scene.workspace().bounds().diagonal();
  const double eps = 1e-9 * std::max(diag, 1e-9);
  const double range = std::min(sc.max_range, 2.0 * diag);
  double t_end = range;
  const Vec2 origin = piece.centre + eps * n;
  const double hit = scene.grid().first_hit(scene.workspace(), origin, d, range);
  if (std::isfinite(hit)) t_end = std::min(t_end, hit - clearance - eps);
  const double t_start = std::max(sc.min_range, clearance + eps);
  if (!(t_end > t_start)) return false;
  // Area-uniform radius in [t_start, t_end].
  const double r = std::sqrt(t_start * t_start + rng.uniform() * (t_end * t_end - t_start * t_start));
  const Vec2 c = origin + r * d;
  if (!kernel.within_constraints(id, c) || !scene.is_free(c, clearance)) return false;
  out = c;
  return true;
}

void finish_planar_guards(const PlanarVisibility& kernel, bool prune, PlanarGuardResult& result) {
  const auto& pieces = kernel.pieces().pieces;
  const std::size_t n = pieces.size();
  parallel_for(result.guards.size(), [&](std::size_t g) {
    kernel.visible_from(result.guards[g].position, result.guards[g].seen);
  });
  std::vector<std::uint32_t> count(n, 0);
  for (const auto& g : result.guards)
    for (auto id : g.seen) ++count[id];
  if (prune && result.guards.size() > 1) {
    // Try the guards that add least first; a guard goes when everything it sees stays seen.
    std::vector<std::size_t> order(result.guards.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return result.guards[a].new_length < result.guards[b].new_length;
    });
    std::vector<std::uint8_t> keep(result.guards.size(), 1);
    for (std::size_t g : order) {
      const auto& seen = result.guards[g].seen;
      if (!std::all_of(seen.begin(), seen.end(), [&](std::uint32_t id) { return count[id] >= 2; }))
        continue;
      keep[g] = 0;
      for (auto id : seen) --count[id];
      ++result.pruned;
    }
    std::vector<PlanarGuard> kept;
    for (std::size_t g = 0; g < result.guards.size(); ++g)
      if (keep[g]) kept.push_back(std::move(result.guards[g]));
    result.guards = std::move(kept);
  }
  result.covered.assign(n, 0);
  result.covered_length = 0.0;
  for (auto& g : result.guards) {
    g.new_length = 0.0;
    g.seen_length = 0.0;
    for (auto id : g.seen) {
      g.seen_length += pieces[id].length;
      if (!result.covered[id]) {
        result.covered[id] = 1;
        g.new_length += pieces[id].length;
      }
    }
    result.covered_length += g.new_length;
  }
  result.unreachable.resize(n, 0);
  result.unreachable_length = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (result.covered[i]) result.unreachable[i] = 0;
    if (result.unreachable[i]) result.unreachable_length += pieces[i].length;
  }
  result.total_length = kernel.pieces().total_length;
}

PlanarGuardResult select_planar_guards(const PlanarVisibility& kernel,
                                       const PlanarGuardOptions& options,
                                       const PlanarGuardProgressCallback& progress) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const auto& pieces = kernel.pieces().pieces;
  const std::size_t n = pieces.size();
  PlanarGuardResult result;
  result.total_length = kernel.pieces().total_length;
  result.unreachable.assign(n, 0);
  std::vector<std::uint8_t> guarded(n, 0);
  OpenIdSet open(n);
  double covered = 0.0, unreachable = 0.0;

  const std::size_t k = options.candidates;
  const std::size_t max_draws = k * options.draws_per_candidate;
  std::vector<Vec2> cands(max_draws);
  std::vector<std::uint8_t> valid(max_draws);
  std::vector<std::vector<std::uint32_t>> seen(k);
  std::vector<double> score(k);
  std::vector<std::size_t> tests(k);

  result.status = CoverageStatus::Complete;
  for (std::uint64_t round = 0;; ++round) {
    const double reachable = result.total_length - unreachable;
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
    Rng pick = Rng::for_item(options.seed, kPickPiece, round);
    const std::uint32_t p = open.at(pick.below(open.size()));

    // Draw k at a time until k are valid; draw i has its own stream, so the accepted set (the
    // first k valid draws by index) does not depend on the thread count.
    std::vector<Vec2> chosen;
    for (std::size_t b = 0; b < max_draws && chosen.size() < k; b += k) {
      const std::size_t m = std::min(k, max_draws - b);
      parallel_for(m, [&](std::size_t j) {
        Rng rng = Rng::for_item(options.seed, hash_combine(kCandidate, round), b + j);
        valid[b + j] = draw_planar_candidate(kernel, p, options.clearance, rng, cands[b + j]);
      });
      result.draws += m;
      for (std::size_t j = 0; j < m && chosen.size() < k; ++j)
        if (valid[b + j]) chosen.push_back(cands[b + j]);
    }
    auto give_up = [&] {
      result.unreachable[p] = 1;
      unreachable += pieces[p].length;
      open.remove(p);
    };
    if (chosen.empty()) {
      give_up();
      continue;
    }
    std::fill(tests.begin(), tests.end(), 0);
    parallel_for(chosen.size(), [&](std::size_t c) {
      kernel.visible_from(chosen[c], seen[c], guarded, &tests[c]);
      double len = 0.0;
      bool sees_p = false;
      for (auto id : seen[c]) {
        len += pieces[id].length;
        sees_p |= id == p;
      }
      score[c] = sees_p ? len : -1.0;  // a candidate that misses p (round-off) cannot win
    });
    result.candidates_scored += chosen.size();
    for (std::size_t c = 0; c < chosen.size(); ++c) result.sight_tests += tests[c];
    std::size_t best = 0;
    for (std::size_t c = 1; c < chosen.size(); ++c)
      if (score[c] > score[best]) best = c;
    if (score[best] < 0.0) {
      give_up();
      continue;
    }
    PlanarGuard g;
    g.position = chosen[best];
    g.new_length = score[best];
    for (auto id : seen[best]) {
      guarded[id] = 1;
      covered += pieces[id].length;
      if (result.unreachable[id]) {  // seen after all: it was reachable
        result.unreachable[id] = 0;
        unreachable -= pieces[id].length;
      }
      open.remove(id);
    }
    result.guards.push_back(std::move(g));
    if (progress)
      progress({result.guards.size(), covered, result.total_length - unreachable, elapsed()});
  }

  const CoverageStatus stop = result.status;
  finish_planar_guards(kernel, options.prune, result);
  if (stop == CoverageStatus::Complete &&
      result.fraction() < options.coverage_target * (1 - 1e-12))
    result.status = CoverageStatus::Partial;
  return result;
}

}  // namespace sightline
