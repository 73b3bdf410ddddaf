#pragma once
// CPU seconds used by this process (all threads, user + system): for benchmarks that must
// compare contenders on a loaded machine, where wall-clock time also counts other processes.
namespace sightline {

// Monotone within a process; only differences are meaningful.
double process_cpu_seconds();

}  // namespace sightline
