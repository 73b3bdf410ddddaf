#pragma once
// Fewer guards from the same work (`--resolve`). The randomized loop scores k candidates a
// round and keeps one; the runners-up are good viewpoints too (each was drawn to see a hard
// patch and saw much of what was unguarded then). The re-solve keeps the best few of every
// round, computes their full visible sets, and solves the cover again over them and the
// loop's guards: greedy set cover by area up to the loop's own stopping rule, then redundancy
// elimination. The loop's guards stay when the re-solve does not find fewer.
#include <cstdint>
#include <span>
#include <vector>

#include "core/free_space/free_space.hpp"
#include "core/geometry/visibility.hpp"

namespace sightline {

struct GuardResult;  // core/guards/guard_selection.hpp

// A candidate the loop scored: where it stood, the round, and its score then (the unguarded
// area it saw, exact or estimated; 0 when it was never scored past its bound).
struct ScoredCandidate {
  Vec3 position = Vec3::Zero();
  std::uint32_t round = 0;
  double score = 0.0;
};

struct ResolveOptions {
  std::size_t per_round = 4;  // runners-up kept per round (by score; the winner is a guard)
  double coverage_target = 0.99;  // of the reachable area, as the loop's
};

struct ResolveStats {
  std::size_t pool = 0;     // guards + kept runners-up
  std::size_t before = 0;   // the loop's guards (after its pruning)
  std::size_t after = 0;    // the re-solve's guards
  bool used = false;        // after < before: the re-solve's guards replaced the loop's
  std::size_t rays = 0;     // occlusion rays of the runners-up's visible sets
  double ms = 0.0;
};

// `count` viewpoints for the re-solve's pool, each drawn as the loop draws a candidate around a
// patch chosen with probability proportional to its area among those not in `unreachable`
// (up to 8 tries per viewpoint; failed ones are left out). Numbered as rounds first, first+1,
// ... with score 1. Deterministic for a seed whatever the thread count.
std::vector<ScoredCandidate> draw_pool(const VisibilityKernel& kernel, const FreeSpace& space,
                                       std::span<const std::uint8_t> unreachable,
                                       std::size_t count, std::uint64_t seed, std::uint32_t first);

// `scored` in the loop's order (round by round). Omnidirectional guards only (a camera's
// orientation is chosen per round against its unguarded area). `result` must be finished
// (finish_guards: full visible sets, coverage). Deterministic whatever the thread count.
ResolveStats resolve_cover(const VisibilityKernel& kernel, std::span<const ScoredCandidate> scored,
                           const ResolveOptions& options, GuardResult& result);

}  // namespace sightline
