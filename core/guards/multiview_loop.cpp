#include "core/guards/multiview_loop.hpp"

#include <algorithm>
#include <chrono>

#include "core/parallel.hpp"
#include "core/random.hpp"

namespace sightline {

MultiViewOutcome run_multiview_loop(const SurfaceWorkspace& ws, const MultiViewRule& rule,
                                    const CoveringOptions& options,
                                    std::span<const PriorView> prior,
                                    const CoverProgressCallback& progress) {
  enum : std::uint64_t { kPick = 1, kDraw = 2 };  // the single-view loop's stream offsets
  options.validate();
  rule.validate();
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const auto& patches = ws.kernel().patches().patches;
  const std::size_t n = patches.size();
  const double total = ws.total_measure();
  std::vector<Vec3> centres(n);
  for (std::size_t i = 0; i < n; ++i) centres[i] = patches[i].centre;
  ViewDemand demand(rule, centres);

  MultiViewOutcome out;
  out.unreachable.assign(n, 0);
  out.given_up.assign(n, 0);
  PatchMask met(n);  // met, or left out (unreachable, given up): not scored any more
  OpenIdSet open(n);
  double covered = 0.0, excluded = 0.0;
  for (std::size_t i = 0; i < std::min(n, options.known_unreachable.size()); ++i) {
    if (!options.known_unreachable[i]) continue;
    const auto id = static_cast<std::uint32_t>(i);
    out.unreachable[i] = 1;
    excluded += ws.measure(id);
    open.remove(id);
    met.set(id);
  }
  auto add_view = [&](const Vec3& position, std::span<const std::uint32_t> seen) {
    for (auto id : seen) {
      if (met.test(id)) continue;
      demand.add(id, position);
      if (demand.met(id)) {
        met.set(id);
        open.remove(id);
        covered += ws.measure(id);
      }
    }
  };
  for (const PriorView& v : prior) add_view(v.position, v.seen);

  const std::size_t k = options.candidates;
  const std::size_t max_draws = k * options.draws_per_candidate;
  std::vector<Pose> draws(max_draws);
  std::vector<std::uint8_t> valid(max_draws);
  std::vector<Pose> chosen;
  std::vector<std::uint32_t> seen;
  for (std::uint64_t round = 0;; ++round) {
    if (covered >= options.coverage_target * (total - excluded) * (1.0 - 1e-12) || open.empty())
      break;
    if (out.guards.size() >= options.max_guards) {
      out.status = CoverageStatus::MaxGuards;
      break;
    }
    if (elapsed() > options.time_limit_s) {
      out.status = CoverageStatus::TimeLimit;
      break;
    }
    if (options.should_stop && options.should_stop()) {
      out.status = CoverageStatus::Stopped;
      break;
    }
    ++out.rounds;
    Rng pick = Rng::for_item(options.seed, ws.stream() + kPick, round);
    const std::uint32_t p = open.at(pick.below(open.size()));

    chosen.clear();
    for (std::size_t b = 0; b < max_draws && chosen.size() < k; b += k) {
      const std::size_t m = std::min(k, max_draws - b);
      parallel_for(m, [&](std::size_t j) {
        Rng rng = Rng::for_item(options.seed, hash_combine(ws.stream() + kDraw, round), b + j);
        valid[b + j] = ws.draw(p, rng, draws[b + j]);
      });
      out.draws += m;
      for (std::size_t j = 0; j < m && chosen.size() < k; ++j)
        if (valid[b + j]) chosen.push_back(draws[b + j]);
    }
    double score = 0.0;
    const std::size_t best = chosen.empty()
                                 ? 0
                                 : ws.choose_for_demand(std::span<Pose>(chosen), p, met, demand,
                                                        seen, score, out.counters);
    if (chosen.empty() || best >= chosen.size()) {
      // No viewpoint at all: unreachable, as in the single-view loop; viewpoints that add
      // nothing to p: given up for the rule.
      (chosen.empty() ? out.unreachable : out.given_up)[p] = 1;
      excluded += ws.measure(p);
      open.remove(p);
      met.set(p);
      continue;
    }
    add_view(chosen[best].position, seen);
    out.guards.push_back(chosen[best]);
    out.new_demand.push_back(score);
    if (progress) progress({out.guards.size(), covered, total - excluded, elapsed()});
  }
  return out;
}

}  // namespace sightline
