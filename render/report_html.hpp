#pragma once
// A self-contained report.html: one file with inline CSS and no network fetches, that shows the
// pictures and tables of one run and links its other outputs by relative name. With a 3D view,
// the page inlines three.js and its scene (a base64 GLB) and runs only those scripts; without,
// it has no script at all. Its Content-Security-Policy forbids every request, so nothing in it
// can reach the network. Every string from the input is HTML-escaped, so a hostile mesh name
// injects nothing.
#include <filesystem>
#include <optional>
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

// The interactive 3D view (render/viewer_scene.hpp); the pictures and tables work without it.
struct ReportViewer {
  std::string glb;   // the scene, binary glTF
  std::string note;  // shown under the view (e.g. how the surface was simplified for display)
};

struct Report {
  std::string title;  // normally the mesh name
  std::optional<ReportViewer> viewer;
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
