#include "core/guards/cover_lp.hpp"

#include <ClpSimplex.hpp>
#include <algorithm>
#include <cmath>

#include "core/random.hpp"

namespace sightline {

CoverLp solve_cover_lp(std::span<const std::vector<std::uint32_t>> sets,
                       std::span<const std::uint8_t> must_cover, std::size_t max_rows) {
  CoverLp out;
  out.columns = sets.size();
  const std::size_t n = must_cover.size();
  // Per element, how many sets cover it and a hash of which (sets are visited in order), in
  // flat arrays: the pool's sets can hold millions of ids.
  std::vector<std::uint32_t> count(n, 0);
  std::vector<std::uint64_t> hash(n, 0);
  for (std::size_t j = 0; j < sets.size(); ++j)
    for (auto e : sets[j])
      if (must_cover[e]) ++count[e], hash[e] = hash_combine(hash[e], j);
  std::vector<std::uint32_t> elements;
  for (std::size_t e = 0; e < n; ++e) {
    if (!must_cover[e]) continue;
    if (count[e] == 0) return out;  // infeasible
    elements.push_back(static_cast<std::uint32_t>(e));
  }
  // Elements covered by the same sets give the same constraint: keep one per (count, hash).
  // A hash collision would drop a distinct row, which can only lower the optimum (still a
  // bound). The most constraining rows (fewest covering sets) come first.
  std::sort(elements.begin(), elements.end(), [&](std::uint32_t a, std::uint32_t b) {
    return count[a] != count[b] ? count[a] < count[b]
                                : hash[a] != hash[b] ? hash[a] < hash[b] : a < b;
  });
  std::vector<std::int32_t> row_of(n, -1);
  std::size_t rows = 0;
  for (std::size_t k = 0; k < elements.size() && rows < max_rows; ++k) {
    const std::uint32_t e = elements[k];
    if (k > 0 && count[elements[k - 1]] == count[e] && hash[elements[k - 1]] == hash[e]) continue;
    row_of[e] = static_cast<std::int32_t>(rows++);
  }
  out.rows = rows;
  out.x.assign(sets.size(), 0.0);
  if (rows == 0) {
    out.solved = true;
    return out;
  }
  // Column-major matrix over the kept rows.
  std::vector<CoinBigIndex> start(sets.size() + 1, 0);
  std::vector<int> index;
  for (std::size_t j = 0; j < sets.size(); ++j) {
    for (auto e : sets[j])
      if (row_of[e] >= 0) index.push_back(row_of[e]);
    std::sort(index.begin() + start[j], index.end());
    start[j + 1] = static_cast<CoinBigIndex>(index.size());
  }
  const std::vector<double> value(index.size(), 1.0);
  const std::vector<double> col_lo(sets.size(), 0.0), col_hi(sets.size(), 1.0),
      obj(sets.size(), 1.0), row_lo(rows, 1.0), row_hi(rows, COIN_DBL_MAX);
  ClpSimplex model;
  model.setLogLevel(0);
  model.loadProblem(static_cast<int>(sets.size()), static_cast<int>(rows), start.data(),
                    index.data(), value.data(), col_lo.data(), col_hi.data(), obj.data(),
                    row_lo.data(), row_hi.data());
  model.dual();
  if (!model.isProvenOptimal()) return out;
  out.solved = true;
  out.value = model.objectiveValue();
  const double* x = model.primalColumnSolution();
  out.x.assign(x, x + sets.size());
  return out;
}

std::size_t cover_lp_bound(const CoverLp& lp) {
  if (!lp.solved) return 0;
  return static_cast<std::size_t>(std::ceil(lp.value - 1e-6));
}

}  // namespace sightline
