#pragma once
// Content hashes of input files, so a rerun can tell an unchanged file from an edited one.
#include <cstdint>
#include <filesystem>
#include <string>

namespace sightline::io {

// 64-bit FNV-1a over the file's bytes. Not cryptographic: it detects edits, not tampering.
// Throws InputError when the file cannot be read.
std::uint64_t hash_file(const std::filesystem::path& path);

// 16 lower-case hex digits.
std::string hash_to_hex(std::uint64_t hash);

}  // namespace sightline::io
