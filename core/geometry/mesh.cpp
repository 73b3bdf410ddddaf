#include "core/geometry/mesh.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "core/error.hpp"
#include "core/geometry/coordinate_limit.hpp"
#include "core/parallel.hpp"

namespace sightline {
namespace {

std::uint64_t position_hash(const Vec3& p) {
  std::uint64_t h = 0x12345;
  for (int i = 0; i < 3; ++i) {
    double c = p[i] == 0.0 ? 0.0 : p[i];  // +0 and -0 weld together
    std::uint64_t bits;
    std::memcpy(&bits, &c, sizeof bits);
    h = (h ^ bits) * 0x100000001B3ull + (h >> 29);
  }
  return h ^ (h >> 31);
}

// Open addressing over vertex indices: a million-triangle file has millions of vertex
// references, and one heap node per position (std::unordered_map) costs more than the rest of
// loading.
class PositionTable {
 public:
  explicit PositionTable(std::size_t n) {
    std::size_t cap = 16;
    while (cap < 2 * n) cap *= 2;
    slots_.assign(cap, kEmpty);
  }
  // The index stored for p, or `index` after storing it when p is new.
  std::uint32_t find_or_insert(const Vec3& p, std::uint32_t index,
                               const std::vector<Vec3>& positions) {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = position_hash(p) & mask;; i = (i + 1) & mask) {
      if (slots_[i] == kEmpty) {
        slots_[i] = index;
        return index;
      }
      if (positions[slots_[i]] == p) return slots_[i];
    }
  }

 private:
  static constexpr std::uint32_t kEmpty = UINT32_MAX;
  std::vector<std::uint32_t> slots_;
};

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

// Closedness of every object. Closed = every directed edge appears once and its reverse
// appears once: with no directed edge twice, that is "the sorted reversed edges equal the sorted
// edges". The reversed keys are made before sorting, so the two sorts of each object are
// independent work items and run in parallel (a one-object mesh, like the plant, still uses two
// cores); the answers do not depend on the thread count. `by_object` lists the triangles object
// by object, object o at [first[o], first[o + 1]). An object with no triangle (all of its were
// degenerate) is not closed.
std::vector<std::uint8_t> objects_closed(const std::vector<Triangle>& tris,
                                         const std::vector<std::uint32_t>& first,
                                         const std::vector<std::uint32_t>& by_object) {
  const std::size_t objects = first.size() - 1, n = by_object.size();
  std::vector<std::uint64_t> keys(3 * n), reversed(3 * n);
  parallel_for_ranges(n, 16384, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const Triangle& t = tris[by_object[i]];
      for (int k = 0; k < 3; ++k) {
        keys[3 * i + k] = edge_key(t[k], t[(k + 1) % 3]);
        reversed[3 * i + k] = edge_key(t[(k + 1) % 3], t[k]);
      }
    }
  });
  parallel_for(2 * objects, [&](std::size_t item) {
    std::vector<std::uint64_t>& v = item % 2 == 0 ? keys : reversed;
    const std::size_t o = item / 2;
    std::sort(v.begin() + 3 * first[o], v.begin() + 3 * first[o + 1]);
  });
  std::vector<std::uint8_t> closed(objects, 0);
  parallel_for(objects, [&](std::size_t o) {
    const auto kb = keys.begin() + 3 * first[o], ke = keys.begin() + 3 * first[o + 1];
    closed[o] = kb != ke && std::adjacent_find(kb, ke) == ke &&
                std::equal(kb, ke, reversed.begin() + 3 * first[o]);
  });
  return closed;
}

}  // namespace

double signed_volume(const Mesh& mesh) {
  double v = 0.0;
  const Vec3 o = mesh.bbox.centre();  // about the centre for precision far from the origin
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] - o, b = mesh.vertices[t[1]] - o,
               c = mesh.vertices[t[2]] - o;
    v += a.dot(b.cross(c));
  }
  return v / 6.0;
}

Mesh build_mesh(RawMesh raw, const MeshBuildOptions& options) {
  if (raw.triangles.empty()) throw GeometryError("the mesh has no triangles");
  if (raw.triangles.size() > options.max_triangles) {
    throw GeometryError("the mesh has " + std::to_string(raw.triangles.size()) +
                        " triangles, more than the allowed " +
                        std::to_string(options.max_triangles));
  }
  for (std::size_t i = 0; i < raw.vertices.size(); ++i) {
    if (!within_coordinate_limit(raw.vertices[i])) {
      // Name the first triangle using it, if any, so the user can find it. The vertex's index
      // is the loader's (a format importer may renumber), so it is not named.
      for (std::size_t t = 0; t < raw.triangles.size(); ++t) {
        const auto& tri = raw.triangles[t];
        if (tri[0] == i || tri[1] == i || tri[2] == i) {
          throw GeometryError("a vertex has " + coordinate_limit_reason(raw.vertices[i]), t);
        }
      }
    }
  }
  for (std::size_t t = 0; t < raw.triangles.size(); ++t) {
    for (auto v : raw.triangles[t]) {
      if (v >= raw.vertices.size()) {
        throw GeometryError("vertex index " + std::to_string(v) + " out of range", t);
      }
    }
  }
  if (raw.object_names.empty()) raw.object_names.push_back("mesh");
  if (raw.object_ids.empty()) raw.object_ids.assign(raw.triangles.size(), 0);
  if (raw.object_ids.size() != raw.triangles.size()) {
    throw GeometryError("object ids (" + std::to_string(raw.object_ids.size()) +
                        ") do not match the triangles (" + std::to_string(raw.triangles.size()) +
                        ")");
  }

  Mesh mesh;
  mesh.object_names = std::move(raw.object_names);

  // Weld identical positions. Vertices no triangle uses are dropped at the same time.
  std::vector<std::uint32_t> remap(raw.vertices.size(), UINT32_MAX);
  PositionTable first_at(options.weld ? raw.vertices.size() : 0);
  std::size_t used = 0;
  for (const auto& tri : raw.triangles) {
    for (auto v : tri) {
      if (remap[v] != UINT32_MAX) continue;
      ++used;
      if (options.weld) {
        const auto next = static_cast<std::uint32_t>(mesh.vertices.size());
        remap[v] = first_at.find_or_insert(raw.vertices[v], next, mesh.vertices);
        if (remap[v] == next) mesh.vertices.push_back(raw.vertices[v]);
      } else {
        remap[v] = static_cast<std::uint32_t>(mesh.vertices.size());
        mesh.vertices.push_back(raw.vertices[v]);
      }
    }
  }
  mesh.vertices_welded = used - mesh.vertices.size();

  Aabb raw_box;
  for (const auto& v : mesh.vertices) raw_box.add(v);
  // Zero-area threshold relative to the model's size, so it works at any scale.
  const double diag = raw_box.diagonal();
  if (diag > 0.0 && diag < kMinModelSize) {  // 0: all degenerate, refused below
    char text[200];
    std::snprintf(text, sizeof text,
                  "the model is %g m across, below the smallest size Sightline can plan on (%g m: "
                  "the ray caster's single precision); check {scale} or {units}",
                  diag, kMinModelSize);
    throw GeometryError(text);
  }
  const double min_double_area = diag * diag * 1e-24;

  mesh.triangles.reserve(raw.triangles.size());
  for (std::size_t t = 0; t < raw.triangles.size(); ++t) {
    Triangle tri = {remap[raw.triangles[t][0]], remap[raw.triangles[t][1]],
                    remap[raw.triangles[t][2]]};
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      ++mesh.degenerate_dropped;
      continue;
    }
    const Vec3& a = mesh.vertices[tri[0]];
    const Vec3 n = (mesh.vertices[tri[1]] - a).cross(mesh.vertices[tri[2]] - a);
    const double double_area = n.norm();
    if (!(double_area > min_double_area) || !std::isfinite(double_area)) {
      ++mesh.degenerate_dropped;
      continue;
    }
    mesh.triangles.push_back(tri);
    mesh.normals.push_back(n / double_area);
    mesh.areas.push_back(0.5 * double_area);
    mesh.object_ids.push_back(raw.object_ids[t]);
    mesh.surface_area += 0.5 * double_area;
  }
  if (mesh.triangles.empty()) {
    throw GeometryError("all " + std::to_string(raw.triangles.size()) +
                        " triangles are degenerate (zero area)");
  }
  for (const auto& t : mesh.triangles) {
    for (auto v : t) mesh.bbox.add(mesh.vertices[v]);
  }
  // Closedness per object: objects may touch or share welded vertices without being one solid.
  std::size_t objects = mesh.object_names.size();
  for (auto o : mesh.object_ids) objects = std::max<std::size_t>(objects, o + 1);
  std::vector<std::uint32_t> first(objects + 1, 0), by_object(mesh.triangles.size());
  for (auto o : mesh.object_ids) ++first[o + 1];
  for (std::size_t o = 0; o < objects; ++o) first[o + 1] += first[o];
  {
    std::vector<std::uint32_t> next(first.begin(), first.end() - 1);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
      by_object[next[mesh.object_ids[t]]++] = static_cast<std::uint32_t>(t);
  }
  while (mesh.object_names.size() < objects) {
    mesh.object_names.push_back("object " + std::to_string(mesh.object_names.size()));
  }
  mesh.object_closed = objects_closed(mesh.triangles, first, by_object);
  mesh.closed = true;
  for (std::size_t o = 0; o < objects; ++o)
    if (first[o] != first[o + 1]) mesh.closed = mesh.closed && mesh.object_closed[o];
  // Whole-mesh flip only: flipping objects one by one would turn cavity walls inside out.
  if (mesh.closed && options.orient_closed_outwards && signed_volume(mesh) < 0.0) {
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
    for (auto& n : mesh.normals) n = -n;
    mesh.orientation_flipped = true;
  }
  return mesh;
}

}  // namespace sightline
