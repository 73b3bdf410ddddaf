#pragma once
// Reading a TOML file for io/ (config and camera files): one place for the not-found and
// syntax-error messages. Internal to sightline_io (toml++ is its private dependency).
#include <toml++/toml.h>

#include <filesystem>
#include <string>
#include <vector>

namespace sightline::io {

// Throws InputError(file, "<what> not found") or InputError(file, "TOML syntax error at line L,
// column C: ...").
toml::table read_toml_file(const std::filesystem::path& file, const std::string& what);

// Throws InputError(file, "line L: unknown key 'K' (did you mean 'k'?)") unless `key` (dashes
// read as underscores) is one of `known`.
void check_toml_key(const std::filesystem::path& file, const std::string& key,
                    const toml::node& node, const std::vector<std::string>& known);

}  // namespace sightline::io
