#pragma once
// Batch manifests: a CSV file with a header row naming a `path` column plus optional columns of
// per-file values (e.g. max_range, scale), one row per input file.
#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace sightline::io {

struct ManifestRow {
  std::size_t line = 0;          // 1-based line of the row in the file, for messages
  std::string path_text;         // the `path` cell as written
  std::filesystem::path path;    // resolved: relative paths against the manifest's folder
  // (column, value) for every non-empty cell besides `path`, in column order.
  std::vector<std::pair<std::string, std::string>> values;
};

struct Manifest {
  std::vector<std::string> columns;  // header names, trimmed and lower-cased
  std::vector<ManifestRow> rows;
};

// Parses RFC 4180 CSV (quoted cells, "" inside quotes, CRLF or LF). Blank lines and lines
// starting with '#' are skipped. Throws InputError(file, reason) when the file cannot be read,
// has no `path` column, repeats a column, has a row with more cells than the header, an
// unterminated quote, or a row with an empty path.
Manifest read_manifest(const std::filesystem::path& file);

}  // namespace sightline::io
