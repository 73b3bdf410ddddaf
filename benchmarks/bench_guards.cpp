// Guard selection alone (no roadmap or tour), for the estimate-then-verify figures: loads a
// mesh, patches it at the default size (grown to the budget), builds free space as the planner
// does (bounding box grown by default_margin, no clearance) and runs select_guards.
// Usage: bench_guards MESH [--exact] [--max-range R] [--threads N] [--time-limit S] [--seed N]
// Prints one line: patches, guards, coverage of reachable, rounds, rays, guard seconds.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "core/free_space/free_space.hpp"
#include "core/geometry/patches.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/geometry/visibility.hpp"
#include "core/guards/guard_selection.hpp"
#include "core/parallel.hpp"
#include "core/planner.hpp"
#include "io/mesh_loader.hpp"

using namespace sightline;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_guards MESH [--exact] [--max-range R] [--threads N] "
                         "[--time-limit S] [--seed N]\n");
    return 2;
  }
  try {
    GuardOptions o;
    SensorConstraints sensor;
    std::size_t threads = 0;
    double time_limit_s = std::numeric_limits<double>::infinity();
    for (int i = 2; i < argc; ++i) {
      const std::string a = argv[i];
      const bool more = i + 1 < argc;
      if (a == "--exact") o.scoring = CandidateScoring::Exact;
      else if (a == "--max-range" && more) sensor.max_range = std::atof(argv[++i]);
      else if (a == "--threads" && more) threads = static_cast<std::size_t>(std::atol(argv[++i]));
      else if (a == "--time-limit" && more)
        time_limit_s = std::atof(argv[++i]);
      else if (a == "--seed" && more) o.seed = static_cast<std::uint64_t>(std::atoll(argv[++i]));
      else {
        std::fprintf(stderr, "bench_guards: unknown argument %s\n", a.c_str());
        return 2;
      }
    }
    ThreadLimit limit(threads);
    const io::LoadedMesh loaded = io::load_mesh(argv[1]);
    const Mesh& mesh = loaded.mesh;
    const RayCaster caster(mesh);
    std::string warning;
    const PatchSet patches = make_patches_within_budget(mesh, 0.0, sensor.max_range, warning);
    if (!warning.empty()) std::fprintf(stderr, "warning: %s\n", warning.c_str());
    const FreeSpace space(caster, mesh, mesh.bbox.grown(default_margin(mesh, sensor)), 0.0);
    const VisibilityKernel kernel(caster, patches, sensor);
    const auto t = std::chrono::steady_clock::now();
    o.stop = StopCondition::after(t, time_limit_s);
    const GuardResult r = select_guards(kernel, space, o);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    std::printf("%s scoring=%s triangles=%zu patches=%zu guards=%zu coverage_of_reachable=%.4f "
                "status=%s rounds=%zu rays=%zu guard_s=%.2f\n",
                argv[1], o.scoring == CandidateScoring::Exact ? "exact" : "estimate",
                mesh.triangle_count(), patches.count(), r.guards.size(),
                r.fraction_of_reachable(), to_string(r.status), r.rounds, r.rays, s);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_guards: %s\n", e.what());
    return 1;
  }
}
