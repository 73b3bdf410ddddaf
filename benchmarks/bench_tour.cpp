// Tour benchmark: random Euclidean instances (uniform in the unit cube), closed and open.
// Prints n, MST pre-order length, improved length, Held-Karp bound, their ratio, wall time and
// CPU time (all threads).
// Usage: bench_tour [n ...] (default 200 1000)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <vector>

#include "core/route/distance_matrix.hpp"
#include "core/random.hpp"
#include "core/route/tour.hpp"

using namespace sightline;

int main(int argc, char** argv) {
  std::vector<std::size_t> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(static_cast<std::size_t>(std::atol(argv[i])));
  if (sizes.empty()) sizes = {200, 1000};
  std::printf("%6s %6s %12s %12s %12s %8s %9s %9s\n", "n", "mode", "mst_preorder", "improved",
              "lower_bound", "ratio", "ms", "cpu_ms");
  for (const std::size_t n : sizes) {
    Rng rng = Rng::for_item(2024, 0, n);
    std::vector<Vec3> p(n);
    for (auto& q : p) q = {rng.uniform(), rng.uniform(), rng.uniform()};
    DistanceMatrix d(n);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) d.set(i, j, (p[i] - p[j]).norm());
    }
    for (const bool closed : {true, false}) {
      TourOptions o;
      o.closed = closed;
      const auto t0 = std::chrono::steady_clock::now();
      const std::clock_t c0 = std::clock();
      const TourResult r = solve_tour(d, o);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      // CPU time of all threads: wall time under load says little on a shared machine.
      const double cpu_ms = 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      std::printf("%6zu %6s %12.4f %12.4f %12.4f %8.4f %9.1f %9.1f\n", n,
                  closed ? "closed" : "open", r.mst_preorder_length, r.improved_length,
                  r.lower_bound, r.improved_length / r.lower_bound, ms, cpu_ms);
    }
  }
  return 0;
}
