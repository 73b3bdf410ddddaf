#pragma once
// Structural checks of glTF (.gltf JSON) and GLB (binary container) files before assimp reads
// them, for inputs on which assimp 5.2's glTF importers crash (found by fuzzing, see
// docs/hardening.md and tests/data/crashers/).
#include <cstdint>
#include <filesystem>
#include <string>

namespace sightline::io {

// `head` holds the first bytes of the file (at least the 20-byte GLB header when the file has
// them). Throws InputError(file, reason) when
// - a GLB header or its JSON chunk header is inconsistent with the file size;
// - the JSON nests deeper than 64 levels (assimp's JSON parser recurses once per level);
// - a skin used by a node has no inverseBindMatrices (optional in glTF 2.0, but assimp 5.2 then dereferences
//   a null accessor and crashes).
// JSON that does not parse is left to assimp, which reports it.
void precheck_gltf(const std::filesystem::path& path, const std::string& head,
                   std::uintmax_t file_size, bool binary);

}  // namespace sightline::io
