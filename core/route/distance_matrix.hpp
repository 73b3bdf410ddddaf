#pragma once
// A dense symmetric matrix of pairwise travel costs between n nodes. The tour module works only
// on this: it knows nothing about geometry. Invariant (enforced on every write): entries are
// finite and non-negative, d(i,j) == d(j,i), and the diagonal is zero.
#include <cstddef>
#include <vector>

namespace sightline {

class DistanceMatrix {
 public:
  DistanceMatrix() = default;
  // n nodes, all distances zero.
  explicit DistanceMatrix(std::size_t n) : n_(n), data_(n * n, 0.0) {}
  // From a full row-major n*n array. Throws ParameterError("distance matrix") unless the size is
  // n*n and every entry is finite, non-negative, symmetric, with a zero diagonal.
  DistanceMatrix(std::size_t n, std::vector<double> row_major);

  std::size_t size() const { return n_; }
  double d(std::size_t i, std::size_t j) const { return data_[i * n_ + j]; }
  // Row i as a contiguous array of n values (for tight loops).
  const double* row(std::size_t i) const { return data_.data() + i * n_; }

  // Sets d(i,j) and d(j,i). Throws ParameterError("distance matrix") for an index out of range,
  // a NaN, infinite or negative value, or a non-zero value on the diagonal.
  void set(std::size_t i, std::size_t j, double value);

 private:
  std::size_t n_ = 0;
  std::vector<double> data_;
};

// Length of visiting `order` in sequence; `closed` adds the edge from the last node back to the
// first (so a closed tour of two nodes counts their edge twice). Empty and single-node orders
// have length 0.
double tour_length(const DistanceMatrix& d, const std::vector<std::size_t>& order, bool closed);

}  // namespace sightline
