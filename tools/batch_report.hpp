#pragma once
// Writes a batch's summary.csv, summary.json and index.html into its OUTDIR, each atomically,
// so a batch killed at any moment leaves a consistent (if not final) summary.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "io/batch_summary.hpp"

namespace sightline::cli {

// `folder_of(row)` is the row's output folder; index.html links it relative to `outdir`.
// Throws InputError when a file cannot be written.
void write_batch_summary(const std::filesystem::path& outdir, const std::vector<io::BatchRow>& rows,
                         const std::function<std::filesystem::path(const io::BatchRow&)>& folder_of);

}  // namespace sightline::cli
