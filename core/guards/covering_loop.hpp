#pragma once
// The paper's randomized incremental art-gallery loop (Danner & Kavraki, after González-Baños &
// Latombe), written once for every kind of workspace (3D surface patches, planar wall pieces)
// and every demand (one view per element, or K views and a pair, core/guards/multiview_demand.hpp).
//
//   while met measure < target * (reachable measure - measure given up):
//     p = a random element (patch, wall piece) whose demand is not met and not given up on
//     draw candidates from the region that sees p, until k are valid
//     keep the candidate that adds to p's demand and meets the most demand (measure-weighted)
//     record its view on every element it sees whose demand is not met
// Every round adds to p's demand, so the loop terminates. An element with no valid candidate
// after k * draws_per_candidate draws is marked unreachable and not retried. With demand 1 a
// later guard that sees it after all meets its demand and clears the mark; with more, it leaves
// the scores, and so does an element whose candidates all fail to add to it (given up).
//
// What a workspace and a demand provide is written as the concepts CoveringWorkspace,
// SingleViewWorkspace and CoveringDemand below.
//
// Deterministic for a seed whatever the thread count: draws come from Rng::for_item streams
// keyed by (seed, round, draw index), the accepted candidates are the first k valid draws by
// index, and choose() must be deterministic too.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "core/open_id_set.hpp"
#include "core/parallel.hpp"
#include "core/patch_mask.hpp"
#include "core/random.hpp"
#include "core/stop_condition.hpp"

namespace sightline {

enum class CoverageStatus {
  Complete,   // the coverage target is met on the whole surface
  Partial,    // met on the reachable surface, but unreachable surface keeps the total below it
  TimeLimit,  // stopped by the time limit
  MaxGuards,  // stopped by the guard limit
  Stopped,    // stopped by the caller (StopCondition::cancelled: Ctrl-C, a GUI's cancel)
  // No guard at all: no reachable free-space position sees any of the surface (the workspace
  // is inside or beside the model, the range too short, the voxel grid too coarse).
  NoFreeSpace,
};
const char* to_string(CoverageStatus status);

// The measure a run must cover: `target` of the `reachable` measure, less the loop's relative
// tolerance (1e-12, so round-off in the sums never asks for one more guard).
inline double target_measure(double target, double reachable) {
  return target * reachable * (1 - 1e-12);
}
// Whether a final coverage fraction meets the target, within the same tolerance. Every stage
// that re-tallies coverage after the loop (pruning, the merge step, guards dropped as
// unreachable) turns a Complete result into Partial when this fails (CoverageResult::finish).
inline bool meets_target(double fraction, double target) {
  return fraction >= target_measure(target, 1.0);
}

// The loop's parameters, shared by every workspace.
struct CoveringOptions {
  double coverage_target = 0.99;        // of the reachable measure, in (0, 1]
  std::size_t candidates = 30;          // k, candidates scored per round
  std::size_t draws_per_candidate = 8;  // bound on draws: k * this before p is unreachable
  std::size_t max_guards = std::numeric_limits<std::size_t>::max();
  std::uint64_t seed = 1;  // the stage's seed (the planner passes the run's, PlanOptions::seed)
  // Elements known to be unreachable before the loop starts (empty = none; e.g. no reachable
  // viewpoint in their sensor cone): never picked as round targets and left out of choose()'s
  // scores and visible sets (as if guarded), so they stay unreachable in the outcome; a final
  // tally over full visible sets (tally_coverage) clears those some guard sees.
  std::vector<std::uint8_t> known_unreachable;
  // Checked once per round on the calling thread: expired ends the loop with status TimeLimit,
  // cancelled with Stopped, each with the guards chosen so far. Default: never.
  StopCondition stop;

  // Throws ParameterError naming the setting (--coverage, --candidates, --max-guards, ...).
  void validate() const;
};

// Where a running loop stands (area in 3D, length in 2D).
struct CoverProgress {
  std::size_t guards;
  double covered;
  double reachable;
  double elapsed_s;
};
using CoverProgressCallback = std::function<void(const CoverProgress&)>;

// Work done by a workspace's choose(), summed over the run.
struct LoopCounters {
  std::size_t candidates_scored = 0;  // candidates whose visible set was computed
  std::size_t tests = 0;              // sight tests (occlusion rays in 3D)
};

template <class Candidate>
struct CoveringOutcome {
  std::vector<Candidate> guards;        // in the order they were chosen
  std::vector<double> new_measure;      // per guard: measure it guarded first (with demand > 1:
                                        // the demand it met, sum of measure x units / units)
  std::vector<std::uint8_t> unreachable;  // per element: no viewpoint found (and never seen)
  std::vector<std::uint8_t> given_up;     // per element, demand > 1: candidates, none added
  CoverageStatus status = CoverageStatus::Complete;  // Complete, TimeLimit, MaxGuards, Stopped
  std::size_t rounds = 0;
  std::size_t draws = 0;
  LoopCounters counters;
};

// What the loop needs of a workspace (3D surface patches, planar wall pieces): elements with a
// measure, and draws of candidates around one of them.
template <class W>
concept CoveringWorkspace = requires(const W& ws, std::uint32_t target, Rng& rng,
                                     typename W::Candidate& out) {
  typename W::Candidate;  // a viewpoint (Vec3, Vec2, a pose, ...)
  { ws.element_count() } -> std::convertible_to<std::size_t>;
  { ws.measure(target) } -> std::convertible_to<double>;  // area or length of one element
  { ws.total_measure() } -> std::convertible_to<double>;  // of all elements
  { ws.stream() } -> std::convertible_to<std::uint64_t>;  // distinguishes its random streams
  // One draw from the region that sees target; false when it fails. Thread-safe.
  { ws.draw(target, rng, out) } -> std::convertible_to<bool>;
};

// A workspace that scores single coverage:
//   choose(cands, target, guarded, seen, score, counters)
// returns the index of the candidate that sees target and the most unguarded measure (ties to
// the lowest index), its unguarded visible set (ascending) in seen and its measure in score;
// cands.size() when none sees target. It may run in parallel inside, and it may settle what a
// draw leaves open in the candidates (a camera's orientation): the winner is taken from cands
// after the call. Deterministic.
template <class W>
concept SingleViewWorkspace = CoveringWorkspace<W> &&
    requires(const W& ws, std::span<typename W::Candidate> cands, std::uint32_t target,
             const PatchMask& guarded, std::vector<std::uint32_t>& seen, double& score,
             LoopCounters& counters) {
  { ws.choose(cands, target, guarded, seen, score, counters) } -> std::convertible_to<std::size_t>;
};

// How much an element needs and how a candidate's gain is counted:
//   units(): the demand of one element (1: single coverage);
//   choose(ws, cands, target, settled, seen, score, counters): as SingleViewWorkspace's
//     choose(), scoring the demand a candidate meets over the elements not in `settled` and
//     requiring that it add to target's; seen: the winner's visible set among them;
//   add(id, winner): records the winner's view of element id; true when id's demand is met;
//   for_each_prior(f): f(position, ids seen) for every view taken before the loop, which the
//     loop records as it records a winner's.
template <class D, class W>
concept CoveringDemand = CoveringWorkspace<W> &&
    requires(D& demand, const D& cdemand, const W& ws, std::span<typename W::Candidate> cands,
             std::uint32_t id, const PatchMask& settled, std::vector<std::uint32_t>& seen,
             double& score, LoopCounters& counters, const typename W::Candidate& winner) {
  { cdemand.units() } -> std::convertible_to<std::size_t>;
  {
    cdemand.choose(ws, cands, id, settled, seen, score, counters)
    } -> std::convertible_to<std::size_t>;
  { demand.add(id, winner) } -> std::convertible_to<bool>;
};

// Single coverage (the paper's loop): an element is met by the first guard that sees it, and a
// candidate's gain is the unguarded measure it sees (the workspace's own choose()).
struct SingleView {
  std::size_t units() const { return 1; }
  template <SingleViewWorkspace Workspace>
  std::size_t choose(const Workspace& ws, std::span<typename Workspace::Candidate> cands,
                     std::uint32_t target, const PatchMask& guarded,
                     std::vector<std::uint32_t>& seen, double& score,
                     LoopCounters& counters) const {
    return ws.choose(cands, target, guarded, seen, score, counters);
  }
  template <class Candidate>
  bool add(std::uint32_t, const Candidate&) const {
    return true;
  }
  template <class F>
  void for_each_prior(F) const {}
};

template <CoveringWorkspace Workspace, class Demand = SingleView>
requires CoveringDemand<Demand, Workspace> CoveringOutcome<typename Workspace::Candidate>
run_covering_loop(const Workspace& ws, const CoveringOptions& options,
                  const CoverProgressCallback& progress = {}, Demand demand = {}) {
  using Candidate = typename Workspace::Candidate;
  enum : std::uint64_t { kPick = 1, kDraw = 2 };  // offsets from the workspace's stream
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const std::size_t n = ws.element_count();
  const double total = ws.total_measure();
  // With demand 1 an element given up stays scored: the first guard that sees it meets it.
  const bool one_unit = demand.units() == 1;

  CoveringOutcome<Candidate> out;
  out.unreachable.assign(n, 0);
  out.given_up.assign(n, 0);
  PatchMask settled(n);  // met, or left out of the scores (known unreachable; given up)
  OpenIdSet open(n);     // still to be picked as a round's target
  double covered = 0.0, excluded = 0.0;  // measure met; measure unreachable or given up
  const std::size_t k = options.candidates;
  const std::size_t max_draws = k * options.draws_per_candidate;
  std::vector<Candidate> draws(max_draws);
  std::vector<std::uint8_t> valid(max_draws);
  std::vector<Candidate> chosen;
  std::vector<std::uint32_t> seen;
  for (std::size_t i = 0; i < std::min(n, options.known_unreachable.size()); ++i) {
    if (!options.known_unreachable[i]) continue;
    out.unreachable[i] = 1;
    excluded += ws.measure(static_cast<std::uint32_t>(i));
    open.remove(static_cast<std::uint32_t>(i));
    // Out of choose() too: no rays or score for them (most are hidden inside the model). One a
    // guard sees after all is found by the caller's final tally, not here.
    settled.set(static_cast<std::uint32_t>(i));
  }
  auto add_view = [&](const auto& where, std::span<const std::uint32_t> ids) {
    for (auto id : ids) {
      if (settled.test(id) || !demand.add(id, where)) continue;
      settled.set(id);
      open.remove(id);
      covered += ws.measure(id);
      if (out.unreachable[id]) {  // seen after all: it was reachable
        out.unreachable[id] = 0;
        excluded -= ws.measure(id);
      }
    }
  };
  demand.for_each_prior(add_view);

  for (std::uint64_t round = 0;; ++round) {
    if (covered >= target_measure(options.coverage_target, total - excluded) || open.empty()) break;
    if (out.guards.size() >= options.max_guards) {
      out.status = CoverageStatus::MaxGuards;
      break;
    }
    if (options.stop.expired()) {
      out.status = CoverageStatus::TimeLimit;
      break;
    }
    if (options.stop.cancelled()) {
      out.status = CoverageStatus::Stopped;
      break;
    }
    ++out.rounds;
    Rng pick = Rng::for_item(options.seed, ws.stream() + kPick, round);
    const std::uint32_t p = open.at(pick.below(open.size()));

    // Draw k at a time until k are valid: draw i uses its own stream, so the accepted set (the
    // first k valid draws by index) does not depend on the thread count.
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
    const std::size_t best = chosen.empty() ? 0
                                            : demand.choose(ws, std::span<Candidate>(chosen), p,
                                                            settled, seen, score, out.counters);
    if (chosen.empty() || best >= chosen.size()) {
      // No viewpoint at all: unreachable. Viewpoints that add nothing to p: with demand 1 only
      // round-off (none sees p), also unreachable; with more, p is given up for the demand.
      (chosen.empty() || one_unit ? out.unreachable : out.given_up)[p] = 1;
      excluded += ws.measure(p);
      open.remove(p);
      if (!one_unit) settled.set(p);
      continue;
    }
    add_view(chosen[best], seen);
    out.guards.push_back(chosen[best]);
    out.new_measure.push_back(score);
    if (progress) progress({out.guards.size(), covered, total - excluded, elapsed()});
  }
  return out;
}

// Redundancy pruning over the guards' full visible sets: guards are tried from the one that
// added least (stable in guard order), and one goes when every element it sees stays seen by
// the guards still kept. Returns keep flags; seen_of(g) and new_of(g) read guard g.
template <class SeenOf, class NewOf>
std::vector<std::uint8_t> redundant_guard_filter(std::size_t guards, std::size_t elements,
                                                 SeenOf seen_of, NewOf new_of) {
  std::vector<std::uint8_t> keep(guards, 1);
  if (guards < 2) return keep;
  std::vector<std::uint32_t> count(elements, 0);
  for (std::size_t g = 0; g < guards; ++g)
    for (auto id : seen_of(g)) ++count[id];
  std::vector<std::size_t> order(guards);
  for (std::size_t i = 0; i < guards; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return new_of(a) < new_of(b); });
  for (std::size_t g : order) {
    const auto& seen = seen_of(g);
    if (!std::all_of(seen.begin(), seen.end(), [&](std::uint32_t id) { return count[id] >= 2; }))
      continue;
    keep[g] = 0;
    for (auto id : seen) --count[id];
  }
  return keep;
}

// Keeps the guards whose flag is set, in order; returns how many went.
template <class Guard>
std::size_t keep_flagged(std::vector<Guard>& guards, const std::vector<std::uint8_t>& keep) {
  std::vector<Guard> kept;
  for (std::size_t g = 0; g < guards.size(); ++g)
    if (keep[g]) kept.push_back(std::move(guards[g]));
  const std::size_t gone = guards.size() - kept.size();
  guards = std::move(kept);
  return gone;
}

// Coverage from the guards' full visible sets, in guard order: fills each guard's new and seen
// measure (through the member pointers), the covered flags and total; clears the unreachable
// mark of every covered element and returns the unreachable measure left.
template <class Guard, class Measure>
double tally_coverage(std::vector<Guard>& guards, std::size_t elements, Measure measure,
                      double Guard::*new_measure, double Guard::*seen_measure,
                      std::vector<std::uint8_t>& covered, double& covered_total,
                      std::vector<std::uint8_t>& unreachable) {
  covered.assign(elements, 0);
  covered_total = 0.0;
  for (auto& g : guards) {
    g.*new_measure = 0.0;
    g.*seen_measure = 0.0;
    for (auto id : g.seen) {
      g.*seen_measure += measure(id);
      if (!covered[id]) {
        covered[id] = 1;
        g.*new_measure += measure(id);
      }
    }
    covered_total += g.*new_measure;
  }
  unreachable.resize(elements, 0);
  double unreachable_total = 0.0;
  for (std::size_t i = 0; i < elements; ++i) {
    if (covered[i]) unreachable[i] = 0;
    if (unreachable[i]) unreachable_total += measure(static_cast<std::uint32_t>(i));
  }
  return unreachable_total;
}

}  // namespace sightline
