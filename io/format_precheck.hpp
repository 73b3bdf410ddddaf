#pragma once
// Cheap structural checks run before assimp sees a file, for corruptions assimp would either
// choke on or silently paper over.
// 1. Element counts declared in OFF and PLY headers. Some assimp loaders allocate whatever a header declares (OFF: `3535352353 6 0` makes
// it zero-fill tens of gigabytes until the machine runs out of memory), so a corrupt header must
// be refused while it is still cheap: every declared element needs at least one byte of file.
// 2. The triangle limit, when a header (OFF, PLY, binary STL) already tells the face count:
// every face is at least one triangle, so a model over the limit is refused before import.
// 3. OBJ face statements without any vertex, which assimp skips with only a log message; they
// mean a truncated or corrupt file, so we refuse it rather than plan on a partial surface.
// 4. PLY headers without an end_header line (within the first 64 KiB), on which assimp's PLY
// reader loops forever.
// 5. glTF / GLB: see io/gltf_precheck.hpp. COLLADA: see io/collada_precheck.hpp. ASCII FBX
// (embedded texture content): see io/fbx_precheck.hpp. Zip containers
// (3MF, and any zip a zip-reading importer of assimp may open): see io/zip_precheck.hpp.
#include <cstddef>
#include <cstdint>
#include <filesystem>

namespace sightline::io {

// Throws InputError(file, reason) when an OFF or PLY header declares more vertices, faces or
// other elements than `file_size` bytes can hold, declares more faces than max_triangles
// (the reason says how to raise the limit), a PLY header has no end_header, or an OBJ has an
// empty `f` statement (the reason gives its line number). Other formats, and headers it cannot parse, pass unchanged
// (assimp reports those itself).
void precheck_format(const std::filesystem::path& path, std::uintmax_t file_size,
                     std::size_t max_triangles);

}  // namespace sightline::io
