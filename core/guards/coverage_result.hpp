#pragma once
// What a covering run returns, written once for 3D (guards over surface patches, measured by
// area, m^2) and 2D (guards over wall pieces, measured by length, m): the guards, per-element
// covered and unreachable marks, the measures, the status and the loop's counters. With it the
// rules every stage applies after the loop:
//   - tally: coverage, seen and new measure from the guards' visible sets;
//   - finish: a Complete result becomes Partial when the coverage misses the target (within
//     the loop's relative tolerance, meets_target);
//   - drop: guards no path reaches leave, and what only they saw becomes unreachable.
// An Element (Guard, PlanarGuard) names its measures through CoverageElement<Element>.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/guards/covering_loop.hpp"

namespace sightline {

// Which members of an element hold the measure it guarded first and all the measure it sees
// (new_area/seen_area in 3D, new_length/seen_length in 2D). Specialised beside each element.
template <class Element>
struct CoverageElement;

template <class Element>
struct CoverageResult {
  std::vector<Element> guards;
  std::vector<std::uint8_t> covered;      // per element: seen by some guard
  std::vector<std::uint8_t> unreachable;  // per element: no viewpoint found (and never seen)
  double total_measure = 0.0;             // of every element (m^2 in 3D, m in 2D)
  double covered_measure = 0.0;
  double unreachable_measure = 0.0;
  CoverageStatus status = CoverageStatus::Complete;
  std::size_t rounds = 0;
  std::size_t candidates_scored = 0;
  std::size_t draws = 0;
  std::size_t pruned = 0;

  // Single-view coverage of the whole measure, and of the reachable measure.
  double fraction() const { return total_measure > 0 ? covered_measure / total_measure : 0.0; }
  double fraction_of_reachable() const {
    const double r = total_measure - unreachable_measure;
    return r > 0 ? covered_measure / r : 0.0;
  }
  bool meets_target(double target) const { return sightline::meets_target(fraction(), target); }

  // The status after a re-tally: Complete becomes Partial when `achieved` (default: fraction())
  // misses the target; every other status stays.
  void finish(double target) { finish(target, fraction()); }
  void finish(double target, double achieved) {
    if (status == CoverageStatus::Complete && !sightline::meets_target(achieved, target))
      status = CoverageStatus::Partial;
  }

  // Covered marks, covered measure, and every guard's seen and new measure (in guard order)
  // from the guards' visible sets; clears the unreachable mark of what some guard sees and sets
  // unreachable_measure to what is left. `measure(id)` is one element's measure, `total` all.
  template <class Measure>
  void tally(std::size_t elements, Measure measure, double total) {
    using E = CoverageElement<Element>;
    unreachable_measure = tally_coverage(guards, elements, measure, E::new_measure, E::seen_measure,
                                         covered, covered_measure, unreachable);
    total_measure = total;
  }

  // Removes the guards with the given indices (ascending) and returns them; `retally(removed)`
  // then recomputes coverage over the guards kept and marks what only the removed ones saw
  // unreachable (3D re-tallies the visible sets, 2D casts them again).
  template <class Retally>
  std::vector<Element> drop(std::span<const std::uint32_t> indices, Retally&& retally) {
    std::vector<Element> removed, kept;
    std::size_t next = 0;
    for (std::size_t g = 0; g < guards.size(); ++g) {
      if (next < indices.size() && indices[next] == g) {
        removed.push_back(std::move(guards[g]));
        ++next;
      } else {
        kept.push_back(std::move(guards[g]));
      }
    }
    guards = std::move(kept);
    retally(std::as_const(removed));
    return removed;
  }
};

}  // namespace sightline
