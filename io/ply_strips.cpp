#include "io/ply_strips.hpp"

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace sightline::io {
namespace {

const PlyProperty* index_list(const PlyElement& e) {
  for (const char* name : {"vertex_indices", "vertex_index"}) {
    if (const auto i = e.find(name); i && e.properties[*i].is_list) return &e.properties[*i];
  }
  return nullptr;
}

class Builder {
 public:
  Builder(std::string file, std::uint64_t vertices, std::size_t max_triangles)
      : file_(std::move(file)), vertices_(vertices), max_triangles_(max_triangles) {}

  void check_index(std::int64_t v, const PlyElement& e, std::uint64_t row) const {
    if (v < 0 || static_cast<std::uint64_t>(v) >= vertices_) {
      throw InputError(file_, "element '" + e.name + "' row " + std::to_string(row) +
                                  ": vertex index " + std::to_string(v) +
                                  " is not below the vertex count " + std::to_string(vertices_));
    }
  }

  void add(std::int64_t a, std::int64_t b, std::int64_t c, RawMesh& raw) const {
    if (raw.triangles.size() >= max_triangles_) {
      throw InputError(file_, "the model has more than the allowed " +
                                  std::to_string(max_triangles_) +
                                  " triangles; raise the limit with --max-triangles to load it");
    }
    raw.triangles.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b),
                             static_cast<std::uint32_t>(c)});
  }

  // One row of a tristrips list: strips separated by -1.
  void strips(const std::vector<std::int64_t>& list, const PlyElement& e, std::uint64_t row,
              PlyStripsMesh& out) const {
    std::size_t start = 0;  // first index of the current strip
    while (start <= list.size()) {
      std::size_t end = start;
      while (end < list.size() && list[end] != -1) check_index(list[end++], e, row);
      if (end > start) ++out.strips;
      for (std::size_t k = start; k + 2 < end; ++k) {
        const std::int64_t a = list[k], b = list[k + 1], c = list[k + 2];
        if (a == b || b == c || a == c) {
          ++out.degenerate_dropped;
          continue;
        }
        if ((k - start) % 2 == 0) {
          add(a, b, c, out.raw);
        } else {
          add(b, a, c, out.raw);
        }
        ++out.strip_triangles;
      }
      start = end + 1;
    }
  }

  // One row of a face list: a polygon, fan-triangulated.
  void face(const std::vector<std::int64_t>& list, const PlyElement& e, std::uint64_t row,
            PlyStripsMesh& out) const {
    for (const std::int64_t v : list) check_index(v, e, row);
    for (std::size_t k = 1; k + 1 < list.size(); ++k) {
      add(list[0], list[k], list[k + 1], out.raw);
      ++out.face_triangles;
    }
  }

 private:
  std::string file_;
  std::uint64_t vertices_;
  std::size_t max_triangles_;
};

}  // namespace

bool ply_has_strips(const PlyHeader& header) {
  const PlyElement* strips = header.find("tristrips");
  return strips != nullptr && index_list(*strips) != nullptr;
}

PlyStripsMesh read_ply_strips(const std::filesystem::path& path, const PlyHeader& header,
                              std::size_t max_triangles) {
  const std::string file = path.string();
  PlyStripsMesh out;
  const PlyElement* vertex = header.find("vertex");
  std::size_t xyz[3] = {0, 0, 0};
  if (vertex != nullptr) {
    const char* names[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      const auto i = vertex->find(names[a]);
      if (!i || vertex->properties[*i].is_list) {
        throw InputError(file,
                         std::string("element 'vertex' has no scalar property '") + names[a] + "'");
      }
      xyz[a] = *i;
    }
    out.vertices = vertex->count;
  }
  if (out.vertices >= std::numeric_limits<std::uint32_t>::max()) {
    throw InputError(file,
                     "too many vertices (" + std::to_string(out.vertices) + ") for 32-bit indices");
  }
  const Builder builder(file, out.vertices, max_triangles);
  // The header check bounded every count by the file's size, so this reservation is backed.
  out.raw.vertices.reserve(static_cast<std::size_t>(out.vertices));

  PlyBodyReader body(path, header);
  std::vector<std::int64_t> list;
  for (const PlyElement& e : header.elements) {
    if (e.properties.empty()) continue;  // rows of nothing: no bytes, and the count is unbounded
    const bool is_vertex = &e == vertex;
    const PlyProperty* strip_list = e.name == "tristrips" ? index_list(e) : nullptr;
    const PlyProperty* face_list = e.name == "face" ? index_list(e) : nullptr;
    if (strip_list != nullptr) out.strip_rows = e.count;
    if (face_list != nullptr) out.face_rows = e.count;
    for (std::uint64_t row = 0; row < e.count; ++row) {
      if (!is_vertex && strip_list == nullptr && face_list == nullptr) {
        body.skip_row(e, row);
        continue;
      }
      double p[3] = {0.0, 0.0, 0.0};
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& prop = e.properties[k];
        if (prop.is_list && &prop != strip_list && &prop != face_list) {
          body.skip(e, row, prop);
        } else if (prop.is_list) {
          body.list(e, row, prop, list);
          if (&prop == strip_list) builder.strips(list, e, row, out);
          if (&prop == face_list) builder.face(list, e, row, out);
        } else {
          const double v = body.scalar(e, row, prop);
          for (int a = 0; a < 3; ++a) {
            if (is_vertex && k == xyz[a]) p[a] = v;
          }
        }
      }
      if (is_vertex) out.raw.vertices.emplace_back(p[0], p[1], p[2]);
    }
  }
  out.raw.object_names = {"object"};  // what the assimp path names a PLY mesh (no node name)
  return out;
}

bool load_ply_strips(const std::filesystem::path& path, double scale, std::size_t max_triangles,
                     RawMesh& raw, FaceAccount& account) {
  const std::optional<PlyHeader> header = read_ply_header(path);
  if (!header || !ply_has_strips(*header)) return false;
  PlyStripsMesh m = read_ply_strips(path, *header, max_triangles);
  for (Vec3& v : m.raw.vertices) v *= scale;
  FaceAccount a;
  a.source = "PLY header";
  a.declared_vertices = m.vertices;
  a.declared_strips = m.strip_rows;
  if (header->find("face") != nullptr) a.declared_faces = m.face_rows;
  a.declared_triangles = m.strip_triangles + m.face_triangles;
  a.triangle_rule = "strips decoded, " + std::to_string(m.strips) + " strips, " +
                    std::to_string(m.degenerate_dropped) +
                    " degenerate strip triangles not counted";
  if (m.face_rows > 0) a.triangle_rule += "; faces n-2 per n-gon";
  a.loaded_triangles = m.raw.triangles.size();
  std::vector<char> used(m.raw.vertices.size(), 0);
  for (const Triangle& t : m.raw.triangles) {
    for (const std::uint32_t v : t) used[v] = 1;
  }
  a.file_vertices = m.vertices;
  a.used_vertices = static_cast<std::uint64_t>(std::count(used.begin(), used.end(), 1));
  raw = std::move(m.raw);
  account = std::move(a);
  return true;
}

}  // namespace sightline::io
