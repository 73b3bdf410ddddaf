#include "core/route/distance_matrix.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace sightline {

namespace {

void check_entry(std::size_t i, std::size_t j, double value) {
  if (!std::isfinite(value) || value < 0.0) {
    throw ParameterError("distance matrix", "entry (" + std::to_string(i) + ", " +
                                                std::to_string(j) +
                                                ") must be finite and non-negative");
  }
  if (i == j && value != 0.0) {
    throw ParameterError("distance matrix",
                         "diagonal entry " + std::to_string(i) + " must be zero");
  }
}

}  // namespace

DistanceMatrix::DistanceMatrix(std::size_t n, std::vector<double> row_major)
    : n_(n), data_(std::move(row_major)) {
  if (data_.size() != n * n) {
    throw ParameterError("distance matrix", "expected " + std::to_string(n * n) + " entries, got " +
                                                std::to_string(data_.size()));
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i; j < n; ++j) {
      check_entry(i, j, d(i, j));
      if (d(i, j) != d(j, i)) {
        throw ParameterError("distance matrix", "not symmetric at (" + std::to_string(i) + ", " +
                                                    std::to_string(j) + ")");
      }
    }
  }
}

void DistanceMatrix::set(std::size_t i, std::size_t j, double value) {
  if (i >= n_ || j >= n_) {
    throw ParameterError("distance matrix", "index (" + std::to_string(i) + ", " +
                                                std::to_string(j) + ") out of range for " +
                                                std::to_string(n_) + " nodes");
  }
  check_entry(i, j, value);
  data_[i * n_ + j] = value;
  data_[j * n_ + i] = value;
}

double tour_length(const DistanceMatrix& d, const std::vector<std::size_t>& order, bool closed) {
  double length = 0.0;
  for (std::size_t k = 1; k < order.size(); ++k) length += d.d(order[k - 1], order[k]);
  if (closed && order.size() >= 2) length += d.d(order.back(), order.front());
  return length;
}

}  // namespace sightline
