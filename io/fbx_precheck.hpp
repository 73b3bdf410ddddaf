#pragma once
// Check of ASCII FBX files before assimp reads them (found by fuzzing, see docs/hardening.md
// and tests/data/crashers/).
#include <filesystem>
#include <string>

namespace sightline::io {

// Whether assimp's FBX importer may read `path`: its name ends in ".fbx" (the one extension
// that importer claims), or no importer or several claim the name and `head` (the file's first
// bytes) holds "fbx" in its first 200 bytes, which is what the FBX importer's signature check
// looks for.
bool fbx_check_for(const std::filesystem::path& path, const std::string& head);

// Throws InputError(file, reason) when an ASCII FBX file has a `Content` element (a Video's
// embedded texture) with a token that is not a quoted string of base64: characters of the
// base64 alphabet only, '=' only as one or two padding characters at the end of a token whose
// length is a multiple of 4, and no length of the form 4k+1. assimp 5.2 sizes the decoded
// buffer from the length alone; when its decoder then produces a different number of bytes (an
// invalid character makes it produce none), it deletes the buffer, throws, catches its own
// exception inside the Video constructor, and the destructor deletes the buffer again: a double
// free that aborts the process. A token that is not a quoted string is read with a length of
// minus two. The reason gives the line and what is wrong. Binary FBX passes unchanged.
void precheck_fbx(const std::filesystem::path& path);

}  // namespace sightline::io
