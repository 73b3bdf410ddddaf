#include "io/face_account.hpp"

#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "io/ascii_lower.hpp"
#include "io/ply_header.hpp"
#include "io/ply_strips.hpp"

namespace sightline::io {
namespace {

constexpr const char* kFanRule = "n-2 per n-gon, from the face lists";

void count_ply(const std::filesystem::path& path, FaceAccount& a) {
  std::optional<PlyHeader> header;
  try {
    header = read_ply_header(path);
  } catch (const InputError& e) {
    a.source = "PLY header";
    a.triangle_rule = "not counted: " + e.reason();
    return;
  }
  if (!header) return;
  a.source = "PLY header";
  if (const PlyElement* v = header->find("vertex")) a.declared_vertices = v->count;
  if (const PlyElement* s = header->find("tristrips")) a.declared_strips = s->count;
  const PlyElement* face = header->find("face");
  if (face != nullptr) a.declared_faces = face->count;
  if (ply_has_strips(*header)) {
    a.triangle_rule = "strips decoded (the loader reads them)";
    return;
  }
  if (face == nullptr) return;
  const PlyProperty* indices = nullptr;
  for (const auto& p : face->properties) {
    if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) indices = &p;
  }
  if (indices == nullptr) {
    a.triangle_rule = "not counted: the face element has no vertex_indices list";
    return;
  }
  try {
    PlyBodyReader body(path, *header);
    std::vector<std::int64_t> list;
    std::uint64_t triangles = 0;
    for (const PlyElement& e : header->elements) {
      if (e.properties.empty()) continue;  // rows of nothing: no bytes, count unbounded
      for (std::uint64_t row = 0; row < e.count; ++row) {
        if (&e != face) {
          body.skip_row(e, row);
          continue;
        }
        for (const auto& p : e.properties) {
          if (&p != indices) {
            body.skip(e, row, p);
            continue;
          }
          body.list(e, row, p, list);
          if (list.size() >= 3) triangles += list.size() - 2;
        }
      }
      if (&e == face) break;  // what follows the faces does not change the count
    }
    a.declared_triangles = triangles;
    a.triangle_rule = kFanRule;
  } catch (const InputError& e) {
    a.triangle_rule = "not counted: " + e.reason();
  }
}

// OFF: [ST][C][N][4][n]OFF [dim] nVertices nFaces nEdges, '#' comments; faces "n i1 .. in".
void count_off(const std::filesystem::path& path, FaceAccount& a) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::vector<std::string> tokens;
  bool binary = false;
  // The header ends with the line that holds the two counts; the body starts after it.
  while (std::getline(in, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    for (std::string w; words >> w;) {
      if (w == "BINARY") {
        binary = true;
      } else {
        tokens.push_back(w);
      }
    }
    std::size_t i = 0;
    if (!tokens.empty() && tokens[0].find("OFF") != std::string::npos) {
      i = tokens[0].find('n') != std::string::npos ? 2 : 1;  // nOFF: a dimension comes first
    }
    if (tokens.size() < i + 2) {
      if (tokens.size() > 8) return;  // no header we understand
      continue;
    }
    std::uint64_t v = 0, f = 0;
    if (!parse_header_count(tokens[i], v) || !parse_header_count(tokens[i + 1], f)) return;
    a.source = "OFF header";
    a.declared_vertices = v;
    a.declared_faces = f;
    break;
  }
  if (!a.declared_faces) return;
  if (binary) {
    a.triangle_rule = "not counted: binary OFF (faces only)";
    return;
  }
  std::uint64_t vertex_lines = 0, face_lines = 0, triangles = 0;
  while (face_lines < *a.declared_faces && std::getline(in, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::string first;
    if (!(words >> first)) continue;
    if (vertex_lines < *a.declared_vertices) {
      ++vertex_lines;
      continue;
    }
    ++face_lines;
    std::uint64_t n = 0;
    if (!parse_header_count(first, n)) {
      a.triangle_rule = "not counted: face " + std::to_string(face_lines - 1) +
                        " does not start with its vertex count";
      return;
    }
    if (n >= 3) triangles += n - 2;
  }
  if (face_lines < *a.declared_faces) {
    a.triangle_rule = "not counted: the file holds only " + std::to_string(face_lines) + " faces";
    return;
  }
  a.declared_triangles = triangles;
  a.triangle_rule = kFanRule;
}

// Binary STL: 80-byte header, uint32 little-endian count, 50 bytes per triangle; taken as
// binary only when the size matches that layout exactly (ASCII STL states no count).
void count_stl(const std::filesystem::path& path, FaceAccount& a) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size < 84) return;
  std::ifstream in(path, std::ios::binary);
  unsigned char head[84];
  if (!in.read(reinterpret_cast<char*>(head), 84)) return;
  std::uint64_t n = 0;
  for (int i = 3; i >= 0; --i) n = (n << 8) | head[80 + i];
  if (size != 84 + 50 * n) return;
  a.source = "binary STL header";
  a.declared_faces = n;
  a.declared_triangles = n;
  a.triangle_rule = "one per record";
}

std::string percent(std::uint64_t part, std::uint64_t whole) {
  std::ostringstream s;
  s.precision(2);
  s << 100.0 * static_cast<double>(part) / static_cast<double>(whole) << "%";
  return s.str();
}

// "the PLY header declares 10 faces (16 triangles, n-2 per n-gon, from the face lists)".
std::string declared_text(const FaceAccount& a) {
  std::ostringstream s;
  s << "the " << a.source << " declares ";
  bool any = false;
  if (a.declared_faces) {
    s << *a.declared_faces << " faces";
    any = true;
  }
  if (a.declared_strips) s << (any ? " and " : "") << *a.declared_strips << " strip rows";
  if (a.declared_triangles) {
    s << " (" << *a.declared_triangles << " triangles, " << a.triangle_rule << ")";
  }
  return s.str();
}

}  // namespace

FaceAccount declared_faces(const std::filesystem::path& path) {
  FaceAccount a;
  const std::string ext = ascii_lower(path.extension().string());
  std::ifstream f(path, std::ios::binary);
  std::string head(64, '\0');
  f.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(f.gcount()));
  std::string first;
  std::istringstream(head) >> first;  // "ply", or an OFF keyword ([ST][C][N][4][n]OFF)
  const auto off = first.find("OFF");
  const bool off_keyword = off != std::string::npos && off + 3 == first.size() &&
                           first.substr(0, off).find_first_not_of("STCN4n") == std::string::npos;
  if (ascii_lower(first.substr(0, 3)) == "ply") {
    count_ply(path, a);
  } else if (ext == ".off" || off_keyword) {
    count_off(path, a);
  } else if (ext == ".stl") {
    count_stl(path, a);
  }
  return a;
}

void count_vertex_use(const aiScene& scene, FaceAccount& account) {
  std::uint64_t total = 0, used = 0;
  std::vector<char> marks;
  for (unsigned mi = 0; mi < scene.mNumMeshes; ++mi) {
    const aiMesh* m = scene.mMeshes[mi];
    if (m == nullptr) continue;
    total += m->mNumVertices;
    marks.assign(m->mNumVertices, 0);
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (unsigned j = 0; j < 3; ++j) {
        if (face.mIndices[j] < m->mNumVertices) marks[face.mIndices[j]] = 1;
      }
    }
    used += static_cast<std::uint64_t>(std::count(marks.begin(), marks.end(), 1));
  }
  account.file_vertices = account.declared_vertices.value_or(total);
  account.used_vertices = std::min(used, account.file_vertices);
}

std::vector<std::string> face_loss_warnings(const FaceAccount& a) {
  std::vector<std::string> out;
  const bool declares = a.declared_faces.value_or(0) > 0 || a.declared_strips.value_or(0) > 0;
  if ((declares || a.loaded_triangles > 0) && a.file_vertices > 0 &&
      a.used_vertices * 100 < a.file_vertices) {
    std::ostringstream s;
    s << "only " << a.used_vertices << " of the file's " << a.file_vertices << " vertices ("
      << percent(a.used_vertices, a.file_vertices) << ") are used by the " << a.loaded_triangles
      << " loaded triangles";
    if (!a.source.empty()) s << "; " << declared_text(a);
    s << ": most of the surface may have been lost in reading";
    out.push_back(s.str());
  }
  if (a.declared_triangles && *a.declared_triangles != a.loaded_triangles) {
    const std::uint64_t d = *a.declared_triangles;
    const std::uint64_t l = a.loaded_triangles;
    std::ostringstream s;
    s << declared_text(a) << ", but " << l << " triangles were loaded (" << (l < d ? d - l : l - d)
      << (l < d ? " missing" : " more") << ")";
    out.push_back(s.str());
  } else if (!a.declared_triangles && a.declared_faces && a.loaded_triangles < *a.declared_faces) {
    // Without the lists, each face is at least one triangle unless it is a point or a line.
    std::ostringstream s;
    s << declared_text(a) << ", but only " << a.loaded_triangles
      << " triangles were loaded (faces of fewer than 3 corners are points and lines)";
    out.push_back(s.str());
  }
  return out;
}

}  // namespace sightline::io
