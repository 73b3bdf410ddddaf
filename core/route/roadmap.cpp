#include "core/route/roadmap.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <nanoflann.hpp>
#include <numeric>
#include <optional>
#include <queue>
#include <unordered_map>
#include <utility>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"

namespace sightline {
namespace {

struct NodeCloud {
  const std::vector<Vec3>* points;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using NodeTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, NodeCloud>,
                                        NodeCloud, 3, std::uint32_t>;

// Union-find whose root is always the smallest id of its set, so component labels do not
// depend on the order unions happen in (they already happen in a fixed order; this also makes
// the label meaningful: the start's component is the one labelled 0).
class RoadmapComponents {
 public:
  void grow(std::size_t n) {
    const std::size_t old = parent_.size();
    parent_.resize(n);
    std::iota(parent_.begin() + static_cast<std::ptrdiff_t>(old), parent_.end(),
              static_cast<std::uint32_t>(old));
  }
  std::uint32_t find(std::uint32_t v) {
    std::uint32_t root = v;
    while (parent_[root] != root) root = parent_[root];
    while (parent_[v] != root) v = std::exchange(parent_[v], root);
    return root;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) parent_[b] = a;
    else parent_[a] = b;
  }

 private:
  std::vector<std::uint32_t> parent_;
};

// Units a voxel link may visit before it gives up on a guard (which then goes back to the
// guard loop, core/guards/hand_back.hpp).
constexpr std::size_t kMaxUnitsPerLink = 4'000'000;

// Purposes for Rng::for_item: one stream per (round, sample).
constexpr std::uint64_t kRoadmapSamplePurpose = 0x524f41444d4150ull;  // "ROADMAP"

struct Builder {
  const FreeSpace& space;
  const RoadmapOptions& options;
  Roadmap& map;
  std::vector<std::uint8_t> valid;  // per node: a free point that may carry edges
  RoadmapComponents sets;
  double diagonal = 0.0;
  double r_min = 0.0;

  std::vector<std::uint32_t> unconnected_guards() {
    std::vector<std::uint32_t> out;
    for (std::size_t g = 0; g < map.guard_count; ++g) {
      const auto v = Roadmap::guard_node(g);
      if (valid[v] && sets.find(v) != 0) out.push_back(v);
    }
    return out;
  }

  // Draws `count` samples for round `round` and appends the free ones as nodes. Returns how many
  // were added.
  std::size_t add_samples(std::size_t count, std::size_t round) {
    const std::vector<std::uint32_t> targets = unconnected_guards();
    const double r_max =
        std::min(diagonal, diagonal / 16.0 * std::ldexp(1.0, static_cast<int>(std::min<std::size_t>(round, 30))));
    const Aabb& box = space.workspace();
    std::vector<Vec3> drawn(count);
    std::vector<std::uint8_t> ok(count, 0);
    std::vector<std::uint32_t> checks(count, 0);
    parallel_for(
        count,
        [&](std::size_t i) {
          Rng rng = Rng::for_item(options.seed, hash_combine(kRoadmapSamplePurpose, round), i);
          for (std::size_t attempt = 0; attempt < options.draws_per_sample; ++attempt) {
            Vec3 p;
            if (!targets.empty() && rng.uniform() < options.near_fraction) {
              const Vec3& centre = map.nodes[targets[rng.below(targets.size())]];
              const double r =
                  r_min < r_max ? r_min * std::pow(r_max / r_min, rng.uniform()) : r_min;
              p = centre + r * rng.unit_vector();
            } else {
              p = Vec3(rng.uniform(box.min.x(), box.max.x()), rng.uniform(box.min.y(), box.max.y()),
                       rng.uniform(box.min.z(), box.max.z()));
            }
            if (!box.contains(p)) continue;  // near samples can fall outside; not worth a query
            ++checks[i];
            if (space.is_free(p)) {
              drawn[i] = p;
              ok[i] = 1;
              return;
            }
          }
        },
        8);
    std::size_t added = 0;
    for (std::size_t i = 0; i < count; ++i) {
      map.stats.point_checks += checks[i];
      if (!ok[i]) continue;
      map.nodes.push_back(drawn[i]);
      valid.push_back(1);
      ++added;
    }
    return added;
  }

  // Connects nodes [first, end) to their k nearest nodes (old or new).
  void connect(std::size_t first) {
    const std::size_t n = map.nodes.size();
    sets.grow(n);
    if (first >= n) return;
    NodeCloud cloud{&map.nodes};
    NodeTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    tree.buildIndex();

    // k + 1 results: the query node itself (and exact duplicates) come back too.
    const std::size_t want = std::min(options.neighbours + 1, n);
    const std::size_t fresh = n - first;
    std::vector<std::uint32_t> found(fresh * want, UINT32_MAX);
    parallel_for(fresh, [&](std::size_t i) {
      const auto v = static_cast<std::uint32_t>(first + i);
      if (!valid[v]) return;
      std::vector<double> dist(want);
      nanoflann::KNNResultSet<double, std::uint32_t> result(want);
      result.init(&found[i * want], dist.data());
      const Vec3& p = map.nodes[v];
      const double q[3] = {p.x(), p.y(), p.z()};
      tree.findNeighbors(result, q, nanoflann::SearchParams());
    }, 64);

    // Candidate pairs in a fixed order (sorted, unique); pairs with an old node are new because
    // the new node did not exist before, pairs of two new nodes are deduplicated here.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> candidates;
    candidates.reserve(found.size());
    for (std::size_t i = 0; i < fresh; ++i) {
      const auto v = static_cast<std::uint32_t>(first + i);
      for (std::size_t j = 0; j < want; ++j) {
        const std::uint32_t u = found[i * want + j];
        if (u == UINT32_MAX || u == v || !valid[u]) continue;
        candidates.emplace_back(std::min(u, v), std::max(u, v));
      }
    }
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());

    std::vector<std::uint8_t> free_flag(candidates.size(), 0);
    parallel_for(candidates.size(), [&](std::size_t i) {
      const auto [a, b] = candidates[i];
      free_flag[i] = space.segment_free(map.nodes[a], map.nodes[b]) ? 1 : 0;
    }, 16);
    map.stats.edge_checks += candidates.size();

    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (!free_flag[i]) continue;
      const auto [a, b] = candidates[i];
      map.edges.push_back({a, b, (map.nodes[a] - map.nodes[b]).norm()});
      sets.unite(a, b);
    }
  }

  // Joins the guards sampling left unconnected through reachable voxels (see the header).
  void connect_through_voxels() {
    const ReachableSpace* rs = space.reachable();
    if (!rs || !map.start_free) return;
    const std::vector<std::uint32_t> targets = unconnected_guards();
    if (targets.empty()) return;
    sets.grow(map.nodes.size());
    const SparseFreeGrid& grid = rs->grid();
    // Per guard: a best-first search over reached units (homogeneous tiles and blocks, leaf
    // voxels), ordered by distance to the start, from the guard's unit until it meets the unit
    // of a node of the start's component. Per unit found: the unit it was reached from and a
    // point on the face they share. Best-first rather than breadth-first: fine leaf voxels
    // near surfaces are numerous, and a search that heads for the start visits few of them.
    struct Step {
      GridUnit from;
      Vec3 face = Vec3::Zero();
      bool first = false;
    };
    std::unordered_map<std::uint64_t, std::uint32_t> source_node;  // source unit -> its node
    auto unit_of = [&](const Vec3& p, GridUnit& u) {
      VoxelIndex c;
      if (!grid.locate(p, c)) return false;
      u = grid.unit_at(c);
      return u.reached;
    };
    for (std::uint32_t v = 0; v < map.nodes.size(); ++v) {
      GridUnit u;
      if (!valid[v] || sets.find(v) != 0 || !unit_of(map.nodes[v], u)) continue;
      source_node.emplace(u.key(), v);
    }
    const Vec3 goal = map.nodes[0];
    auto priority = [&](const GridUnit& u) {
      const Aabb b = grid.unit_box(u);
      return (b.min.cwiseMax(goal.cwiseMin(b.max)) - goal).norm();
    };
    std::vector<std::pair<GridUnit, Vec3>> next;
    for (std::size_t k = 0; k < targets.size(); ++k) {
      GridUnit first;
      if (!unit_of(map.nodes[targets[k]], first)) continue;
      std::unordered_map<std::uint64_t, Step> found;
      using Entry = std::pair<double, std::uint64_t>;  // (priority, key): a fixed order
      std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
      std::unordered_map<std::uint64_t, GridUnit> units;
      found.emplace(first.key(), Step{first, Vec3::Zero(), true});
      units.emplace(first.key(), first);
      open.emplace(priority(first), first.key());
      std::optional<GridUnit> hit;
      for (std::size_t pops = 0; !open.empty() && pops < kMaxUnitsPerLink; ++pops) {
        const GridUnit u = units.at(open.top().second);
        open.pop();
        if (source_node.count(u.key())) {
          hit = u;
          break;
        }
        grid.neighbours(u, next);
        for (const auto& [w, face] : next) {
          if (!w.reached || !found.emplace(w.key(), Step{u, face, false}).second) continue;
          units.emplace(w.key(), w);
          open.emplace(priority(w), w.key());
        }
      }
      if (!hit) continue;
      // The chain from the source unit back to the guard, reversed: through the centre of
      // every leaf voxel on the way (only voxel centres are known free there) and the face
      // points between units (segments inside a homogeneous unit lie in a free box).
      std::vector<Vec3> back;
      GridUnit u = *hit;
      for (;;) {
        if (u.kind == GridUnit::Voxel) back.push_back(grid.centre(u.lo));
        const Step& st = found.at(u.key());
        if (st.first) break;
        back.push_back(st.face);
        u = st.from;
      }
      std::vector<Vec3> pts{map.nodes[targets[k]]};
      pts.insert(pts.end(), back.rbegin(), back.rend());
      const std::uint32_t end_node = source_node.at(hit->key());
      pts.push_back(map.nodes[end_node]);
      // The two end steps join a node to its unit's centre; the grid certifies only what lies
      // between centres and in homogeneous units, so these are checked.
      if (!space.segment_free(pts[0], pts[1]) ||
          !space.segment_free(pts[pts.size() - 2], pts.back())) {
        continue;
      }
      // Shorten: from each kept point jump as far ahead (up to 64 points) as a free segment
      // allows; a single step is free by the grid's certificate (see sparse_grid.hpp).
      std::uint32_t prev = targets[k];
      for (std::size_t a = 0; a + 1 < pts.size();) {
        std::size_t b = a + 1;
        for (std::size_t step = 64; step >= 2; step /= 2) {
          const std::size_t c = std::min(pts.size() - 1, a + step);
          if (c > b && space.segment_free(pts[a], pts[c])) {
            b = c;
            break;
          }
        }
        ++map.stats.edge_checks;
        std::uint32_t node = end_node;
        if (b + 1 < pts.size()) {
          node = static_cast<std::uint32_t>(map.nodes.size());
          map.nodes.push_back(pts[b]);
          valid.push_back(1);
          sets.grow(map.nodes.size());
        }
        map.edges.push_back({std::min(prev, node), std::max(prev, node), (pts[b] - pts[a]).norm()});
        sets.unite(prev, node);
        prev = node;
        a = b;
      }
      ++map.stats.voxel_links;
    }
  }

  void finish() {
    const std::size_t n = map.nodes.size();
    sets.grow(n);
    std::sort(map.edges.begin(), map.edges.end(), [](const RoadmapEdge& x, const RoadmapEdge& y) {
      return x.a != y.a ? x.a < y.a : x.b < y.b;
    });
    map.offsets.assign(n + 1, 0);
    for (const auto& e : map.edges) {
      ++map.offsets[e.a + 1];
      ++map.offsets[e.b + 1];
    }
    for (std::size_t v = 0; v < n; ++v) map.offsets[v + 1] += map.offsets[v];
    map.adjacency.assign(map.offsets.back(), 0);
    map.weights.assign(map.offsets.back(), 0.0);
    std::vector<std::uint32_t> cursor(map.offsets.begin(), map.offsets.end() - 1);
    // Edges are sorted, so each node's neighbour list comes out in ascending order.
    for (const auto& e : map.edges) {
      map.adjacency[cursor[e.a]] = e.b;
      map.weights[cursor[e.a]++] = e.length;
      map.adjacency[cursor[e.b]] = e.a;
      map.weights[cursor[e.b]++] = e.length;
    }
    map.component.resize(n);
    for (std::size_t v = 0; v < n; ++v) map.component[v] = sets.find(static_cast<std::uint32_t>(v));
    map.guard_reachable.assign(map.guard_count, 0);
    map.unreachable_guards.clear();
    for (std::size_t g = 0; g < map.guard_count; ++g) {
      const auto v = Roadmap::guard_node(g);
      const bool reach = map.start_free && valid[v] && map.component[v] == 0;
      map.guard_reachable[g] = reach ? 1 : 0;
      if (!reach) map.unreachable_guards.push_back(static_cast<std::uint32_t>(g));
    }
    map.stats.nodes = n;
    map.stats.edges = map.edges.size();
  }
};

}  // namespace

void RoadmapOptions::validate() const {
  if (neighbours < 1) throw ParameterError("roadmap.neighbours", "must be >= 1");
  if (max_nodes < 1 || max_nodes > UINT32_MAX / 2) {
    throw ParameterError("roadmap.max_nodes", "must be in [1, 2^31)");
  }
  if (!(near_fraction >= 0.0 && near_fraction <= 1.0)) {
    throw ParameterError("roadmap.near_fraction", "must be in [0, 1]");
  }
  if (draws_per_sample < 1) throw ParameterError("roadmap.draws_per_sample", "must be >= 1");
}

Roadmap build_roadmap(const FreeSpace& space, std::span<const Vec3> guards, const Vec3& start,
                      const RoadmapOptions& options) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  if (guards.size() + 1 > UINT32_MAX / 2) {
    throw ParameterError("guards", "too many guards for one roadmap");
  }
  Roadmap map;
  map.guard_count = guards.size();
  map.nodes.reserve(1 + guards.size());
  map.nodes.push_back(start);
  map.nodes.insert(map.nodes.end(), guards.begin(), guards.end());

  Builder b{space, options, map, {}, {}, 0.0, 0.0};
  b.valid.resize(map.nodes.size());
  parallel_for(map.nodes.size(), [&](std::size_t v) {
    b.valid[v] = space.is_free(map.nodes[v]) ? 1 : 0;
  }, 16);
  map.stats.point_checks += map.nodes.size();
  map.start_free = b.valid[0] != 0;
  b.sets.grow(map.nodes.size());
  b.diagonal = space.workspace().diagonal();
  b.r_min = std::max(2.0 * space.clearance(), b.diagonal / 1000.0);

  if (map.start_free) {
    const std::size_t fixed = map.nodes.size();
    const std::size_t budget = options.max_nodes > fixed ? options.max_nodes - fixed : 0;
    const std::size_t initial = std::min(
        budget, options.initial_samples ? options.initial_samples
                                        : std::max<std::size_t>(100, guards.size()));
    b.add_samples(initial, 0);
    b.connect(0);
    std::size_t round = 1;
    std::size_t stalled = 0;
    std::size_t left = b.unconnected_guards().size();
    while (left > 0 && map.nodes.size() < options.max_nodes &&
           (options.max_stalled_rounds == 0 || stalled < options.max_stalled_rounds)) {
      const std::size_t first = map.nodes.size();
      // Automatic batches scale with the guards still unconnected: a couple of guards in
      // pockets should not add hundreds of nodes per round (every node slows shortest paths).
      const std::size_t batch =
          options.batch ? options.batch : std::max<std::size_t>(100, 8 * left);
      const std::size_t count = std::min(batch, options.max_nodes - first);
      // A round where no draw found a free point means the budget of draws is hopeless.
      if (b.add_samples(count, round) == 0) break;
      b.connect(first);
      ++round;
      const std::size_t now = b.unconnected_guards().size();
      stalled = now < left ? 0 : stalled + 1;
      left = now;
      if (options.stop.expired()) break;
    }
    map.stats.rounds = round - 1;
    if (options.voxel_links) b.connect_through_voxels();
  }
  b.finish();
  map.stats.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return map;
}

bool joins_start(const FreeSpace& space, const Roadmap& map, const Vec3& p, std::size_t tries) {
  if (!map.start_free || !space.is_free(p)) return false;
  std::vector<std::pair<double, std::uint32_t>> near;
  for (std::uint32_t v = 0; v < map.nodes.size(); ++v)
    if (map.component[v] == 0) near.emplace_back((map.nodes[v] - p).squaredNorm(), v);
  const std::size_t k = std::min(tries, near.size());
  std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end());
  for (std::size_t i = 0; i < k; ++i)
    if (space.segment_free(p, map.nodes[near[i].second])) return true;
  return false;
}

}  // namespace sightline
