#pragma once
// Greedy set cover by measure (lazy): repeatedly take the set adding the most uncovered measure
// (ties to the lower index) until the covered measure reaches `stop_at`. Stale gains are upper
// bounds (gains only shrink), so a popped gain that is still exact is the maximum. Used by the
// grid-pool greedy selector and by the cover re-solve over a run's scored candidates.
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace sightline {

struct SetCoverResult {
  std::vector<std::size_t> chosen;  // set indices, in the order taken
  std::vector<double> gain;         // per chosen set: the measure it added
  double covered = 0.0;
  bool stopped = false;  // `keep_going` returned false before stop_at was reached
};

// sets[j]: element ids (< measure.size()). `keep_going(taken)` is asked before each pick
// (limits: guard count, time); empty = no limit.
SetCoverResult greedy_set_cover(std::span<const std::vector<std::uint32_t>> sets,
                                std::span<const double> measure, double stop_at,
                                const std::function<bool(std::size_t)>& keep_going = {});

// Greedy set cover up to `stop_at`, then redundancy pruning of the sets taken (the one that
// added least tried first): the sets kept, in the order taken, each with the measure it added
// when taken. An irredundant cover no larger than greedy's.
SetCoverResult greedy_irredundant_cover(std::span<const std::vector<std::uint32_t>> sets,
                                        std::span<const double> measure, double stop_at);

}  // namespace sightline
