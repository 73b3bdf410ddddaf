#pragma once
// TOML configuration files for command-line tools. A file's keys are the long flag names with
// dashes written as underscores (or dashes): `max_range = 3.0` means `--max-range 3.0`.
#include <filesystem>
#include <string>
#include <vector>

namespace sightline::io {

// Reads a flat TOML table and returns it as command-line arguments, in file order:
// numbers and strings become `--key value`; booleans `--key` when true and nothing when false;
// arrays of numbers become `--key a,b,c`. Throws InputError(file, reason) for a missing file,
// a TOML syntax error (with line and column) or a nested table. With `known` (the keys the
// command takes, '_' spelling), a key outside it is an InputError naming the file, the line and
// the key, with the nearest known key as a suggestion.
std::vector<std::string> config_to_arguments(const std::filesystem::path& file,
                                             const std::vector<std::string>& known = {});

}  // namespace sightline::io
