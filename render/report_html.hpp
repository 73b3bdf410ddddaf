#pragma once
// A self-contained report.html: one file with inline CSS, no scripts and no network fetches, that
// shows the pictures and tables of one run and links its other outputs by relative name. Every
// string from the input is HTML-escaped, so a hostile mesh name injects nothing.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace sightline::render {

struct ReportImage {
  std::string file;     // relative to the report, e.g. "view_iso.png"
  std::string caption;  // shown under the picture
};

struct ReportRow {
  std::string label;
  std::string value;
};

struct ReportLink {
  std::string label;  // e.g. "plan (JSON)"
  std::string href;   // relative, e.g. "plan.json"
};

struct Report {
  std::string title;  // normally the mesh name
  std::vector<ReportImage> images;
  std::vector<ReportRow> metrics;
  std::vector<ReportRow> parameters;
  std::vector<ReportLink> links;
};

// & < > " ' replaced by character references; valid in text and in quoted attribute values.
std::string html_escape(std::string_view text);

// Makes an escaped, always-relative URL out of a file name: a value that would be read as an
// absolute URL or scheme (e.g. "javascript:...", "/etc/x", "//host/x") gets a "./" prefix so the
// browser treats it as a file beside the report; spaces and other unsafe bytes are
// percent-encoded.
std::string relative_href(std::string_view file);

// The whole document.
std::string report_html(const Report& report);

// Writes report_html(report) to `path` atomically. Throws InputError(path, reason) on failure.
void write_report_html(const std::filesystem::path& path, const Report& report);

}  // namespace sightline::render
