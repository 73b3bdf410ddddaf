#pragma once
// Structural checks of zip containers (3MF packages, zipped COLLADA, Quake 3 pk3) before assimp
// opens them. assimp 5.2 reads zips with minizip and `ai_assert`s on two outcomes that a corrupt
// file produces, which abort the whole process (found by fuzzing, see docs/hardening.md):
// an entry whose CRC-32 does not match its data (ZipArchiveIOSystem.cpp:272) and a 3MF package
// whose root relationship names a model part it cannot open (D3MFOpcPackage.cpp:170).
#include <filesystem>

namespace sightline::io {

// Which checks apply. `zip_expected`: the file's extension says it is a zip (.3mf), so a file
// minizip cannot open is refused; otherwise such a file is not a zip and passes unchanged.
// `package_3mf`: the file is read as a 3MF package, so `_rels/.rels` and its start-part
// relationship must exist (other zips are checked only if they hold `_rels/.rels`).
struct ZipCheck {
  bool zip_expected = false;
  bool package_3mf = false;
};

// Reads the archive with minizip (the library assimp reads it with, so the entry list and
// sizes are the ones assimp sees) and throws InputError(file, reason) when
// - zip_expected and the file is not a zip archive, or its central directory is corrupt;
// - an entry's name contains "/../" (assimp's path simplification mishandles it);
// - a non-empty entry cannot be opened (compression method other than stored/deflate,
//   local header inconsistent with the directory), its deflate data is corrupt, it inflates to
//   a size other than the directory says, or its CRC-32 (computed with zlib) differs from the
//   stored one. Every non-empty entry is inflated once, in 64 KiB pieces (no allocation of the
//   declared size);
// - `_rels/.rels` is present but not well-formed XML, or its 3MF start-part relationship
//   names a part that is not in the archive; for package_3mf also when `_rels/.rels` or its
//   start-part relationship is missing.
// The reason names the entry and what is wrong with it.
void precheck_zip(const std::filesystem::path& path, ZipCheck check);

// Which ZipCheck assimp's reading of `path` calls for, decided like assimp picks an importer:
// a name whose extension exactly one importer claims is read by that importer only, so only the
// zip-reading importers (3MF, COLLADA's .zae path, Quake 3 BSP) can open it as a zip; a name
// no importer or several claim is tried by every importer's signature check, 3MF's included.
// Returns false when no zip reader can see the file at all.
bool zip_check_for(const std::filesystem::path& path, ZipCheck& check);

}  // namespace sightline::io
