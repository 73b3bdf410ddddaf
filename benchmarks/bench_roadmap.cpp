// Connecting guards on a cluttered scene: random boxes in a 20 m cube, guards at random free
// points. Prints roadmap, shortest-paths, tour and path times, and the tour's length over the
// Held-Karp 1-tree lower bound (and the MST pre-order walk's, for comparison).
//   bench_roadmap [boxes=80] [clearance=0.3] [seed=1]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/free_space/free_space.hpp"
#include "core/route/inspection_path.hpp"
#include "core/geometry/mesh.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"
#include "core/geometry/ray_caster.hpp"
#include "core/route/roadmap.hpp"
#include "core/route/shortest_paths.hpp"
#include "core/route/tour.hpp"

using namespace sightline;

namespace {

void add_box(RawMesh& raw, const Vec3& lo, const Vec3& hi) {
  const auto base = static_cast<std::uint32_t>(raw.vertices.size());
  for (int i = 0; i < 8; ++i) {
    raw.vertices.push_back({(i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                            (i & 4) ? hi.z() : lo.z()});
  }
  const Triangle faces[12] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                              {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) raw.triangles.push_back({f[0] + base, f[1] + base, f[2] + base});
}

std::vector<Vec3> free_points(const FreeSpace& space, std::size_t count, std::uint64_t seed) {
  std::vector<Vec3> out;
  const Aabb& w = space.workspace();
  for (std::uint64_t i = 0; out.size() < count; ++i) {
    Rng rng = Rng::for_item(seed, 11, i);
    const Vec3 p(rng.uniform(w.min.x(), w.max.x()), rng.uniform(w.min.y(), w.max.y()),
                 rng.uniform(w.min.z(), w.max.z()));
    if (space.is_free(p)) out.push_back(p);
  }
  return out;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t boxes = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 80;
  const double clearance = argc > 2 ? std::strtod(argv[2], nullptr) : 0.3;
  const std::uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1;

  RawMesh raw;
  for (std::size_t i = 0; i < boxes; ++i) {
    Rng rng = Rng::for_item(seed, 1, i);
    const Vec3 c(rng.uniform(-9, 9), rng.uniform(-9, 9), rng.uniform(-9, 9));
    const Vec3 h(rng.uniform(0.25, 2.0), rng.uniform(0.25, 2.0), rng.uniform(0.25, 2.0));
    add_box(raw, c - h, c + h);
  }
  const Mesh mesh = build_mesh(raw);
  const RayCaster caster(mesh);
  Aabb workspace;
  workspace.add(Vec3::Constant(-10));
  workspace.add(Vec3::Constant(10));
  const FreeSpace space(caster, mesh, workspace, clearance);
  std::printf("scene: %zu boxes, %zu triangles, 20 m cube, clearance %.2f m, %zu threads\n",
              boxes, mesh.triangle_count(), clearance, hardware_threads());

  for (std::size_t guards_n : {200u, 1000u}) {
    const std::vector<Vec3> guards = free_points(space, guards_n, seed + 100);
    const Vec3 start = free_points(space, 1, seed + 200).front();
    RoadmapOptions options;
    options.seed = seed;
    const Roadmap map = build_roadmap(space, guards, start, options);
    const ShortestPaths sp = compute_shortest_paths(map);
    auto t0 = std::chrono::steady_clock::now();
    TourOptions tour_options;
    tour_options.closed = true;
    tour_options.seed = seed;
    const TourResult tour = solve_tour(DistanceMatrix(sp.n, sp.distance), tour_options);
    const double tour_ms = ms_since(t0);
    const std::vector<std::size_t>& order = tour.order;
    t0 = std::chrono::steady_clock::now();
    const InspectionPath path = build_inspection_path(space, map, sp, order, true);
    const double path_ms = ms_since(t0);
    double legs = 0.0;
    for (std::size_t i = 0; i < sp.n; ++i) legs += sp.at(order[i], order[(i + 1) % sp.n]);
    std::printf(
        "             tour %.1f ms: mst walk %.2f m (%.3f x bound), improved %.2f m (%.4f x "
        "bound), lower bound %.2f m\n"
        "             roadmap + shortest paths + tour: %.1f ms\n",
        tour_ms, tour.mst_preorder_length, tour.mst_preorder_length / tour.lower_bound,
        tour.improved_length, tour.improved_length / tour.lower_bound, tour.lower_bound,
        map.stats.build_ms + sp.compute_ms + tour_ms);
    std::printf(
        "guards %5zu: nodes %6zu  edges %7zu  rounds %zu  edge checks %7zu  point checks %7zu  "
        "unreachable %zu\n"
        "             roadmap %8.1f ms  shortest paths %7.1f ms  (n = %zu)  total %8.1f ms\n"
        "             inspection path (tour order): %.1f ms, roadmap legs %.1f m -> "
        "shortcut %.1f m, %zu -> %zu points\n",
        guards_n, map.stats.nodes, map.stats.edges, map.stats.rounds, map.stats.edge_checks,
        map.stats.point_checks, map.unreachable_guards.size(), map.stats.build_ms, sp.compute_ms,
        sp.n, map.stats.build_ms + sp.compute_ms, path_ms, legs, path.path_length,
        path.roadmap_points, path.points.size());
    for (std::uint32_t g : map.unreachable_guards) {
      std::printf("             unreachable guard %u: distance to surface %.3f m\n", g,
                  caster.distance_to_surface(guards[g]));
    }
  }
  return 0;
}
