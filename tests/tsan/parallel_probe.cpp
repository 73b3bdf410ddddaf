// ThreadSanitizer check of core/parallel.cpp (built only with -DSIGHTLINE_TSAN=ON): the TBB
// patterns every stage uses, with the results read back on the calling thread. Clean code must
// give no report with scripts/tsan.supp; `race` adds a deliberate race between items, which
// must still be reported (so the annotations and suppressions do not hide our own races).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <vector>

#include "core/parallel.hpp"

int main(int argc, char** argv) {
  const bool race = argc > 1 && std::strcmp(argv[1], "race") == 0;
  double total = 0.0;
  long shared = 0;
  for (int round = 0; round < 20; ++round) {
    std::vector<double> out(10000);
    sightline::parallel_for(out.size(), [&](std::size_t i) { out[i] = 0.5 * static_cast<double>(i); }, 16);
    for (double v : out) total += v;
    {
      sightline::ThreadLimit limit(static_cast<std::size_t>(round % 2 + 1));
      std::vector<int> w(100);
      sightline::parallel_for(w.size(), [&](std::size_t i) { w[i] = static_cast<int>(i); });
      total += w[99];
    }
    std::vector<int> r(8);
    sightline::run_concurrently(r.size(), 4, [&](std::size_t i) { r[i] = 2 * static_cast<int>(i); });
    total += r[7];
    if (race) {
      // Two items that wait for each other (bounded), so they run on two threads when TBB has
      // a worker, then both write `shared` unsynchronised: TSan must name this line.
      std::atomic<int> arrived{0};
      sightline::parallel_for(2, [&](std::size_t i) {
        ++arrived;
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
        while (arrived.load() < 2 && std::chrono::steady_clock::now() < until) {
        }
        shared += static_cast<long>(i) + 1;  // the race
      });
    }
  }
  // 20 rounds of sum(0.5 i, i < 10000) + 99 + 14
  const double expected = 20.0 * (0.5 * 9999.0 * 10000.0 / 2.0 + 99.0 + 14.0);
  std::printf("total %.1f (expected %.1f)%s %ld\n", total, expected, race ? " with a race" : "",
              shared);
  return total == expected ? 0 : 1;
}
