#pragma once
// Structural check of COLLADA (.dae) files before assimp reads them (found by fuzzing, see
// docs/hardening.md and tests/data/crashers/).
#include <filesystem>

namespace sightline::io {

// Throws InputError(file, reason) when the text of an integer list element (<p>, <vcount>,
// <v>, <h>, <int_array>) holds a character other than digits, signs and white space: assimp
// 5.2's COLLADA reader then stops advancing and appends zeros forever (a hang that grows memory
// without bound). The reason names the element and its line.
void precheck_collada(const std::filesystem::path& path);

}  // namespace sightline::io
