#pragma once
// The linear-programming relaxation of set cover (COIN-OR CLP):
//   minimise sum_j x_j  subject to  sum_{j : e in S_j} x_j >= 1 for every element e,  0 <= x <= 1.
// Its optimum is a lower bound on the size of every cover drawn from these sets (and only from
// these sets): a bound relative to the pool, not to all possible viewpoints.
#include <cstdint>
#include <span>
#include <vector>

namespace sightline {

struct CoverLp {
  bool solved = false;   // CLP proved the optimum
  double value = 0.0;    // the LP optimum (0 when nothing is to be covered)
  std::size_t rows = 0;  // distinct element constraints after merging identical ones
  std::size_t columns = 0;
  std::vector<double> x;  // per set, the LP solution
};

// `sets[j]` lists the element ids set j covers (ascending, < element_count); `must_cover[e]`
// marks the elements to cover. Every marked element must lie in some set (else the LP is
// infeasible and solved is false). Identical constraints are merged; when more than `max_rows`
// distinct ones remain, only the max_rows with the fewest covering sets (the most constraining)
// are kept: dropping constraints can only lower the optimum, so the result stays a lower bound.
CoverLp solve_cover_lp(std::span<const std::vector<std::uint32_t>> sets,
                       std::span<const std::uint8_t> must_cover,
                       std::size_t max_rows = SIZE_MAX);

// The integer bound the LP gives: ceil(value) up to round-off; 0 when not solved.
std::size_t cover_lp_bound(const CoverLp& lp);

}  // namespace sightline
