#include "core/guards/cover_lp.hpp"

#include <ClpSimplex.hpp>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/random.hpp"

namespace sightline {

CoverLp solve_cover_lp(std::span<const std::vector<std::uint32_t>> sets,
                       std::span<const std::uint8_t> must_cover, std::size_t max_rows) {
  CoverLp out;
  out.columns = sets.size();
  // Per element, the sets covering it (ascending, as sets are visited in order).
  std::vector<std::vector<std::uint32_t>> by_element(must_cover.size());
  for (std::size_t j = 0; j < sets.size(); ++j)
    for (auto e : sets[j])
      if (must_cover[e]) by_element[e].push_back(static_cast<std::uint32_t>(j));
  // Elements covered by the same sets give the same constraint: keep one.
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> seen_rows;
  std::vector<const std::vector<std::uint32_t>*> rows;
  for (std::size_t e = 0; e < must_cover.size(); ++e) {
    if (!must_cover[e]) continue;
    const auto& r = by_element[e];
    if (r.empty()) return out;  // infeasible
    std::uint64_t h = r.size();
    for (auto j : r) h = hash_combine(h, j);
    auto& bucket = seen_rows[h];
    const bool dup = std::any_of(bucket.begin(), bucket.end(),
                                 [&](std::uint32_t other) { return by_element[other] == r; });
    if (dup) continue;
    bucket.push_back(static_cast<std::uint32_t>(e));
    rows.push_back(&r);
  }
  if (rows.size() > max_rows) {
    std::stable_sort(rows.begin(), rows.end(),
                     [](const auto* a, const auto* b) { return a->size() < b->size(); });
    rows.resize(max_rows);
  }
  out.rows = rows.size();
  out.x.assign(sets.size(), 0.0);
  if (rows.empty()) {
    out.solved = true;
    return out;
  }
  // Column-major matrix.
  std::vector<CoinBigIndex> start(sets.size() + 1, 0);
  for (const auto* r : rows)
    for (auto j : *r) ++start[j + 1];
  for (std::size_t j = 0; j < sets.size(); ++j) start[j + 1] += start[j];
  std::vector<int> index(static_cast<std::size_t>(start.back()));
  std::vector<double> value(index.size(), 1.0);
  std::vector<CoinBigIndex> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (auto j : *rows[i]) index[static_cast<std::size_t>(fill[j]++)] = static_cast<int>(i);
  const std::vector<double> col_lo(sets.size(), 0.0), col_hi(sets.size(), 1.0),
      obj(sets.size(), 1.0), row_lo(rows.size(), 1.0), row_hi(rows.size(), COIN_DBL_MAX);
  ClpSimplex model;
  model.setLogLevel(0);
  model.loadProblem(static_cast<int>(sets.size()), static_cast<int>(rows.size()), start.data(),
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
