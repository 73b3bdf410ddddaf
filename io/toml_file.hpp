#pragma once
// Reading a TOML file for io/ (config and camera files): one place for the not-found and
// syntax-error messages. Internal to sightline_io (toml++ is its private dependency).
#include <toml++/toml.h>

#include <filesystem>
#include <string>

namespace sightline::io {

// Throws InputError(file, "<what> not found") or InputError(file, "TOML syntax error at line L,
// column C: ...").
toml::table read_toml_file(const std::filesystem::path& file, const std::string& what);

}  // namespace sightline::io
