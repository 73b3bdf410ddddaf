#pragma once
// What a mesh file says it holds against what was loaded from it, so that a file whose faces an
// importer silently dropped is reported with numbers instead of being planned as a fraction of
// itself (assimp 5.2 reads a PLY of triangle strips as one triangle, with no error).
//
// Declared counts are read where a format states them: the PLY header (`element face N`,
// `element tristrips N`), the OFF header, the binary STL triangle count. Polygons count as the
// triangles a fan makes of them, n-2 per n-gon (what the importer's triangulation yields for a
// simple polygon; faces of 1 or 2 corners make none, they are points and lines), counted from
// the face lists where the file is read (PLY ASCII and binary, ASCII OFF); a binary STL record
// is one triangle; binary OFF states only the face count.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

struct aiScene;

namespace sightline::io {

struct FaceAccount {
  std::string source;  // e.g. "PLY header"; empty: the file states no count
  std::optional<std::uint64_t> declared_faces;      // face rows or records the header declares
  std::optional<std::uint64_t> declared_strips;     // PLY tristrips rows
  std::optional<std::uint64_t> declared_triangles;  // triangles those make (rule above)
  std::string triangle_rule;                       // how declared_triangles was counted, or why not
  std::optional<std::uint64_t> declared_vertices;  // the header's vertex count
  std::uint64_t file_vertices = 0;     // declared_vertices, else the importer's vertex total
  std::uint64_t used_vertices = 0;     // vertices used by a loaded triangle (at most file_vertices)
  std::uint64_t loaded_triangles = 0;  // triangles the reader delivered, before cleaning
};

// Counts that `path` declares (PLY, OFF, binary STL; other formats give an empty source). Never
// throws for a malformed body: the triangles are then left uncounted and triangle_rule says why
// (the importer reports the file itself).
FaceAccount declared_faces(const std::filesystem::path& path);

// Fills file_vertices (when no header stated it) and used_vertices from an imported scene:
// every mesh once, a vertex used when a triangle of its mesh refers to it.
void count_vertex_use(const aiScene& scene, FaceAccount& account);

// The messages a loaded file deserves: fewer than 1% of its vertices used by any triangle while
// it has faces, or a loaded triangle count different from the declared one. Empty if neither.
std::vector<std::string> face_loss_warnings(const FaceAccount& account);

}  // namespace sightline::io
