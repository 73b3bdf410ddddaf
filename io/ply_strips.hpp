#pragma once
// PLY files whose surface is stored as triangle strips (a `tristrips` element with a
// `vertex_indices` list, as in the Stanford and Cyberware scans). assimp 5.2's PLY reader turns
// such a file into one triangle and drops the rest without an error, so these files are read
// here instead, before assimp sees them. Every other PLY file is left to assimp.
//
// Strip decoding: a list holds one or more strips separated by -1 (the restart marker; in a
// binary file an unsigned index with all bits set is -1 too). Within a strip of indices
// v0 v1 v2 v3 ..., triangle k (k = 0, 1, ...) is (v_k, v_k+1, v_k+2) for even k and
// (v_k+1, v_k, v_k+2) for odd k, so every triangle has the winding of the first. The parity
// counts from the strip's start, so a degenerate triangle (two equal indices; strips use them
// to turn corners or join pieces) keeps the winding of those after it; it is dropped and
// counted. A `face` element in the same file is read too (fan triangulation, n-2 per n-gon).
#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "core/geometry/mesh.hpp"
#include "io/face_account.hpp"
#include "io/ply_header.hpp"

namespace sightline::io {

struct PlyStripsMesh {
  RawMesh raw;                           // one object, coordinates as in the file (unscaled)
  std::uint64_t vertices = 0;            // rows of the vertex element
  std::uint64_t strip_rows = 0;          // rows of the tristrips element
  std::uint64_t strips = 0;              // strips in them (pieces between restarts)
  std::uint64_t strip_triangles = 0;     // decoded non-degenerate strip triangles
  std::uint64_t degenerate_dropped = 0;  // strip triangles dropped for repeating an index
  std::uint64_t face_rows = 0;           // rows of a face element, if any
  std::uint64_t face_triangles = 0;      // triangles those make (n-2 per n-gon)
};

// Whether `header` has a `tristrips` element with a `vertex_indices` (or `vertex_index`) list.
bool ply_has_strips(const PlyHeader& header);

// Reads a PLY file for which ply_has_strips(header) holds. Throws InputError naming the file
// and the element and row for: a vertex element without x, y and z scalars, an index list
// that is not integer, an index that is negative (other than the -1 restart) or not below the
// vertex count, more than `max_triangles` triangles in total (the reason says how to raise the
// limit), more than 2^32 - 1 vertices, and anything the body reader refuses (truncation, list
// lengths the file cannot hold, non-numbers).
PlyStripsMesh read_ply_strips(const std::filesystem::path& path, const PlyHeader& header,
                              std::size_t max_triangles);

// The mesh loader's entry point. When `path` is a PLY file with triangle strips, reads it into
// `raw` (coordinates times `scale`), fills `account` (declared and loaded counts) and returns
// true; otherwise returns false and changes nothing. Throws as read_ply_strips.
bool load_ply_strips(const std::filesystem::path& path, double scale, std::size_t max_triangles,
                     RawMesh& raw, FaceAccount& account);

}  // namespace sightline::io
