// The paper's three planar experiments (Danner & Kavraki 2000, Section 2.3):
//   bench_planar [scenes_dir=scenes] [threads=0 (all)] [seed=1]
// Figure 4: hilbert2 (the "simple workspace": order 2, 66 edges), 60 deg, no range
//           (paper: 23 guards, 1.6 s + 0.5 s);
// Figure 5: hilbert4 (1026 edges), no constraints (90 deg, no range)
//           (paper: 165 guards, 278.9 s + 190.3 s);
// Figure 6: corridors, 50 deg, range 5 m = half a 10 m side corridor
//           (paper: 56 guards, 1.97 s + 0.41 s).
// Prints guards, coverage, guard-selection ms and connection ms (roadmap + all-pairs
// shortest paths between the guards).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/parallel.hpp"
#include "core/planar/guards.hpp"
#include "core/planar/roadmap.hpp"
#include "io/planar_file.hpp"

using namespace sightline;

namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

void run(const std::filesystem::path& file, double incidence_deg, double range, std::uint64_t seed,
         const char* paper) {
  const PlanarScene scene = io::load_planar_scene(file, io::PlanarMode::Interior);
  SensorConstraints sc;
  sc.max_incidence_deg = incidence_deg;
  sc.max_range = range;
  const PlanarPieceSet pieces = make_pieces(scene.workspace(), default_piece_length(scene.workspace(), range));
  const PlanarVisibility kernel(scene, pieces, sc);
  PlanarGuardOptions opt;
  opt.seed = seed;
  const auto t0 = std::chrono::steady_clock::now();
  const PlanarGuardResult g = select_planar_guards(kernel, opt);
  const double guard_ms = ms_since(t0);
  std::vector<Vec2> pts;
  for (const auto& x : g.guards) pts.push_back(x.position);
  const auto t1 = std::chrono::steady_clock::now();
  const PlanarRoadmap rm = build_planar_roadmap(scene, pts);
  const PlanarDistances d = planar_shortest_paths(rm);
  const double connect_ms = ms_since(t1);
  std::printf(
      "%-18s edges %5zu pieces %6zu incidence %4.0f range %6s | guards %4zu coverage %.4f (%s) "
      "rounds %zu sight tests %zu | guards %8.1f ms  connection %7.1f ms (nodes %zu, edges %zu, "
      "connected %s) | paper: %s\n",
      file.filename().string().c_str(), scene.workspace().edges().size(), pieces.count(),
      incidence_deg, std::isfinite(range) ? std::to_string(range).substr(0, 4).c_str() : "none",
      g.guards.size(), g.fraction(), to_string(g.status), g.rounds, g.sight_tests, guard_ms,
      connect_ms, rm.nodes.size(), rm.edge_count, d.connected() ? "yes" : "no", paper);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::filesystem::path dir = argc > 1 ? argv[1] : "scenes";
    const std::size_t threads = argc > 2 ? std::stoul(argv[2]) : 0;
    const std::uint64_t seed = argc > 3 ? std::stoull(argv[3]) : 1;
    ThreadLimit limit(threads);
    std::printf("threads: %zu of %zu\n", threads ? threads : hardware_threads(), hardware_threads());
    run(dir / "hilbert2.geojson", 60.0, kInf, seed, "23 guards, 1.6 s + 0.5 s");
    run(dir / "hilbert4.geojson", 90.0, kInf, seed, "165 guards, 278.9 s + 190.3 s");
    run(dir / "corridors.geojson", 50.0, 5.0, seed, "56 guards, 1.97 s + 0.41 s");
    run(dir / "office.geojson", 60.0, 8.0, seed, "(not in the paper)");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
