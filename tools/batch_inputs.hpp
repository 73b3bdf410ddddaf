#pragma once
// What `sightline batch` works on: input files collected from the command line (files, folders,
// manifests), their unique output folder names, and the shard a run takes.
#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace sightline::cli {

struct BatchInput {
  std::filesystem::path path;  // the file to plan on
  // Relative path that names and orders it: a folder's files relative to the folder, a
  // manifest's as written, a file given directly by its file name.
  std::string relative;
  // Per-file plan flag values from a manifest: (column, cell), e.g. ("max_range", "5").
  std::vector<std::pair<std::string, std::string>> overrides;
  // The manifest and its 1-based line the row came from (empty, 0: not from a manifest).
  std::filesystem::path manifest;
  std::size_t line = 0;
  std::size_t index = 0;  // position after sorting, over all shards
  std::string name;       // unique folder inside OUTDIR
};

// Expands the command line's inputs: a folder contributes its mesh files (recursively, hidden
// entries skipped, `outdir` skipped when it is inside), a .csv file is a manifest, any other
// file is taken as given. The result is sorted by relative path (then path), duplicates
// removed, indexed and named. Throws ParameterError for an input that does not exist or a
// malformed manifest (both usage errors), InputError for an unreadable folder.
std::vector<BatchInput> collect_batch_inputs(const std::vector<std::string>& args,
                                             const std::filesystem::path& outdir);

// A relative path turned into one safe folder name: components joined by "__", every byte but
// [A-Za-z0-9._+-] replaced by '_', leading dots and dashes dropped (so ".." and "." vanish),
// at most 120 bytes, never empty. The result cannot name a parent, hidden or nested folder.
std::string sanitize_name(const std::string& relative);

// Sets every input's unique `name` in the given order: sanitize_name, then "-2", "-3", ... on a
// clash (case-insensitive, so OUTDIR survives a copy to a case-insensitive disk). The batch's
// own files (summary.csv, summary.json, index.html) count as taken.
void assign_names(std::vector<BatchInput>& inputs);

// `--shard K/N`: this run takes the inputs whose index % N == K - 1.
struct Shard {
  std::size_t k = 1;
  std::size_t n = 1;
  bool takes(std::size_t index) const { return index % n == k - 1; }
};
// Parses "K/N" with 1 <= K <= N; throws ParameterError("shard", ...).
Shard parse_shard(const std::string& text);

}  // namespace sightline::cli
