// The route stages alone on a stored plan's guards: roadmap, shortest paths, tour and
// shortened path over the plan's own free space (same workspace, clearance and seed), so their
// settings can be compared without planning the guards again.
//   bench_route_plan MESH PLAN.json [nearest=16] [smoothing_passes=30] [min_gain=1e-3] [threads=0]
// Prints each stage's wall time in ms and the lengths (tour on the shortest-paths matrix, its
// lower bound, the final path).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "core/free_space/free_space.hpp"
#include "core/free_space/prepare.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/parallel.hpp"
#include "core/route/inspection_path.hpp"
#include "core/route/roadmap.hpp"
#include "core/route/shortest_paths.hpp"
#include "core/route/tour.hpp"
#include "io/mesh_loader.hpp"
#include "io/plan_reader.hpp"

using namespace sightline;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Vec3 vec(const nlohmann::ordered_json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(
        stderr, "usage: bench_route_plan MESH PLAN.json [nearest] [passes] [min_gain] [threads]\n");
    return 2;
  }
  const io::StoredPlan plan = io::read_plan(argv[2]);
  ShortestPathOptions spo;
  if (argc > 3) spo.nearest = std::strtoul(argv[3], nullptr, 10);
  ShortcutOptions so;
  if (argc > 4) so.smoothing_passes = std::strtoul(argv[4], nullptr, 10);
  if (argc > 5) so.min_gain = std::strtod(argv[5], nullptr);
  ThreadLimit limit(argc > 6 ? std::strtoul(argv[6], nullptr, 10) : 0);

  const io::LoadedMesh loaded = io::load_mesh(argv[1], io::load_options(plan));
  const Mesh& mesh = loaded.mesh;
  const RayCaster caster(mesh);
  Aabb workspace;
  workspace.add(vec(plan.json["workspace"]["min"]));
  workspace.add(vec(plan.json["workspace"]["max"]));
  const double clearance = plan.clearance.value_or(0.0);
  ReachableOptions ro = reachable_options(mesh, plan.sensor, clearance, plan.patch_size);
  const ReachableSpace reachable(mesh, workspace, clearance, ro);
  const FreeSpace space(caster, mesh, workspace, clearance, &reachable);
  const auto seed = plan.json["seed"].get<std::uint64_t>();

  auto t = std::chrono::steady_clock::now();
  RoadmapOptions rmo;
  rmo.seed = seed;
  const Roadmap roadmap = build_roadmap(space, plan.guards, plan.start, rmo);
  const double roadmap_ms = ms_since(t);
  t = std::chrono::steady_clock::now();
  const ShortestPaths paths = compute_shortest_paths(roadmap, spo);
  const double paths_ms = ms_since(t);
  t = std::chrono::steady_clock::now();
  const DistanceMatrix d(paths.n, paths.distance);
  std::optional<DistanceMatrix> lower;
  if (!paths.exact) lower.emplace(paths.n, paths.lower);
  TourOptions to;
  to.closed = plan.closed;
  to.seed = seed;
  to.bound_distances = lower ? &*lower : nullptr;
  const TourResult tour = solve_tour(d, to);
  const double tour_ms = ms_since(t);
  t = std::chrono::steady_clock::now();
  const InspectionPath path =
      build_inspection_path(space, roadmap, paths, tour.order, plan.closed, so);
  const double path_ms = ms_since(t);
  std::printf(
      "guards %zu nodes %zu nearest %zu (legs %zu + %zu%s) passes %zu gain %g | roadmap %.0f ms, "
      "shortest paths %.0f ms, tour %.0f ms, path %.0f ms | tour %.1f m (bound %.1f), path "
      "%.1f m, %zu points\n",
      plan.guards.size(), roadmap.node_count(), spo.nearest, paths.nearest_legs, paths.voronoi_legs,
      paths.exact ? ", exact" : "", so.smoothing_passes, so.min_gain, roadmap_ms, paths_ms, tour_ms,
      path_ms, tour.improved_length, tour.lower_bound, path.path_length, path.points.size());
  return 0;
}
