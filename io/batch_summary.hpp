#pragma once
// The batch summary formats: summary.csv, summary.json (also read back by batch-merge and by
// reruns) and index.html.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sightline::io {

// One input of a batch.
struct BatchRow {
  std::size_t index = 0;     // position in the sorted input list of the whole batch (all shards)
  std::string input;         // the input file's path
  std::string name;          // its output folder, relative to the batch's OUTDIR
  std::string status = "pending";  // pending (not finished yet), ok, partial, failed, timeout
  std::string error;         // why it failed or timed out; empty otherwise
  std::string plan_status;   // plan.json's status (complete, partial, time_limit, max_guards)
  std::size_t triangles = 0;
  double area = 0.0;
  double coverage = 0.0;               // fraction of the surface seen
  double coverage_of_reachable = 0.0;
  std::size_t guards = 0;
  std::size_t unreachable_guards = 0;
  double path_length = 0.0;
  double seconds = 0.0;      // wall time of the job (of the run that made it, when skipped)
  bool skipped = false;      // outputs reused from an earlier run
  // Why the job was planned again alone, in a process of its own, after the reused batch worker
  // that had it was lost (crashed, exited, hung past the time limit); empty otherwise. In the
  // JSON files and index.html; summary.csv keeps its columns (scripts read `skipped` as last).
  std::string retried;
};

nlohmann::ordered_json row_to_json(const BatchRow& row);
// Throws InputError(origin, ...) on a malformed row.
BatchRow row_from_json(const nlohmann::json& j, const std::string& origin);

// Header + one line per row; cells quoted when needed (RFC 4180).
std::string summary_to_csv(const std::vector<BatchRow>& rows);
// {"schema": "sightline.batch/1", "counts": {...}, "rows": [...]}. Bytes that are not UTF-8
// (file names can hold any) are replaced, never a reason to fail.
std::string summary_to_json(const std::vector<BatchRow>& rows);
// Reads summary_to_json's output; throws InputError(file, ...).
std::vector<BatchRow> read_summary_json(const std::filesystem::path& file);

// A row as index.html shows it.
struct HtmlRow {
  BatchRow row;
  std::string folder;      // link target folder, relative to index.html ('/'-separated)
  bool thumbnail = false;  // folder/view_iso.png exists
  bool report = false;     // folder/report.html exists
};

// A self-contained page (inline style and script, no network): a sortable table, thumbnails,
// failed and timed-out rows highlighted. Every text is HTML-escaped, every link percent-encoded.
std::string summary_to_html(const std::vector<HtmlRow>& rows, const std::string& title);

// & < > " ' as entities.
std::string html_escape(const std::string& text);

}  // namespace sightline::io
