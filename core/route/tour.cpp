#include "core/route/tour.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/route/tour_bound.hpp"
#include "core/route/tour_construction.hpp"
#include "core/route/tour_improvement.hpp"

namespace sightline {

TourResult solve_tour(const DistanceMatrix& d, const TourOptions& options) {
  const std::size_t n = d.size();
  if (n > 0 && options.start >= n) {
    throw ParameterError("start", "node " + std::to_string(options.start) + " out of range for " +
                                      std::to_string(n) + " nodes");
  }
  TourResult result;
  if (n == 0) return result;
  if (options.bound_distances && options.bound_distances->size() != n) {
    throw ParameterError("bound_distances", "has " +
                                                std::to_string(options.bound_distances->size()) +
                                                " nodes, the tour " + std::to_string(n));
  }

  result.order = mst_preorder(d, options.start);
  result.mst_preorder_length = tour_length(d, result.order, options.closed);
  std::vector<std::size_t> other;
  if (n == 3 && !options.closed) {
    // Two candidate paths; take the shorter (the first on a tie, as the walk ordered them).
    other = {result.order[0], result.order[2], result.order[1]};
    if (tour_length(d, other, false) < result.mst_preorder_length) std::swap(result.order, other);
  }
  if (n <= 3) {
    // Every closed tour of <= 3 nodes has the same length: nothing to improve, bound exact
    // (on the bound's matrix: the shortest of the same candidates there).
    result.improved_length = tour_length(d, result.order, options.closed);
    result.lower_bound = result.improved_length;
    if (const DistanceMatrix* b = options.bound_distances) {
      double best = tour_length(*b, result.order, options.closed);
      if (!other.empty()) best = std::min(best, tour_length(*b, other, false));
      result.lower_bound = std::min(best, result.improved_length);
    }
    return result;
  }

  // First descent alone: its length is a good enough upper bound for the bound's step sizes,
  // so the perturbation rounds and the bound can then run side by side (two independent tasks,
  // same results for any thread count).
  ImprovementOptions descent;
  descent.kicks = 0;
  const std::vector<std::size_t> local = improve_tour(d, result.order, options.closed, descent);
  const double local_length = tour_length(d, local, options.closed);

  std::vector<std::size_t> improved;
  double bound = 0.0;
  parallel_for(2, [&](std::size_t task) {
    if (task == 0) {
      ImprovementOptions improve;
      improve.seed = options.seed;
      improve.stop = options.stop;
      improved = improve_tour(d, local, options.closed, improve);
    } else {
      BoundOptions b;
      b.closed = options.closed;
      b.start = options.start;
      b.upper_bound = std::min(local_length, result.mst_preorder_length);
      b.stop = options.stop;
      bound = held_karp_bound(options.bound_distances ? *options.bound_distances : d, b);
    }
  });
  const double improved_length = tour_length(d, improved, options.closed);
  if (improved_length <= result.mst_preorder_length) {
    result.order = std::move(improved);
    result.improved_length = improved_length;
  } else {
    result.improved_length = result.mst_preorder_length;  // rounding guard; not expected
  }
  // The bound may equal the optimum, and then rounding could put it a hair above our tour.
  result.lower_bound = std::min(bound, result.improved_length);
  return result;
}

}  // namespace sightline
