#include "render/report_html.hpp"

#include "io/atomic_file.hpp"
#include "io/base64.hpp"
#include "render/viewer_scripts.hpp"

namespace sightline::render {
namespace {

const char* kStyle = R"(
body { font-family: system-ui, sans-serif; margin: 0; background: #f4f6f8; color: #1e2024; }
header { background: #242830; color: #eceef2; padding: 16px 24px; }
header h1 { margin: 0; font-size: 22px; word-break: break-all; }
main { padding: 16px 24px; }
.images { display: flex; flex-wrap: wrap; gap: 16px; }
figure { margin: 0; background: #fff; border: 1px solid #c8ccd2; padding: 8px; }
figure img { display: block; max-width: 100%; width: 560px; height: auto; }
figcaption { font-size: 13px; margin-top: 6px; color: #4a4f58; }
.tables { display: flex; flex-wrap: wrap; gap: 24px; margin-top: 20px; }
table { border-collapse: collapse; background: #fff; min-width: 320px; }
caption { text-align: left; font-weight: 600; padding: 4px 0; }
th, td { border: 1px solid #c8ccd2; padding: 4px 10px; text-align: left; font-size: 14px; }
th { background: #eef0f3; font-weight: 500; }
ul.links { margin-top: 20px; }
)";

const char* kViewerStyle = R"(
.viewer { background: #fff; border: 1px solid #c8ccd2; margin-bottom: 16px; }
.viewer-bar { display: flex; flex-wrap: wrap; gap: 14px; align-items: center; padding: 6px 10px;
  font-size: 14px; border-bottom: 1px solid #c8ccd2; }
#sl-view { height: 600px; background: #eef1f5; display: flex; align-items: center;
  justify-content: center; color: #4a4f58; }
#sl-view canvas { display: block; }
#sl-info { padding: 6px 10px; font-size: 14px; min-height: 1.4em; }
.viewer-note { padding: 0 10px 6px; font-size: 13px; color: #4a4f58; margin: 0; }
)";

// The 3D view: toggles, the drawing area (a message until the script replaces it), the scene
// as base64 in a data block (a script element of a non-JavaScript type, never run), then the
// scripts.
void viewer(std::string& out, const ReportViewer& v) {
  out += "<section class=\"viewer\">\n<div class=\"viewer-bar\"><strong>3D view</strong>";
  for (const char* name : {"path", "guards", "numbers", "frusta", "unreachable"}) {
    out += std::string("<label><input type=\"checkbox\" id=\"sl-show-") + name + "\" checked> " +
           (std::string(name) == "unreachable" ? "unreachable surface"
            : std::string(name) == "numbers"   ? "guard numbers"
                                               : name) +
           "</label>";
  }
  out += "<span>drag: turn, right-drag: pan, wheel: zoom</span></div>\n";
  out +=
      "<div id=\"sl-view\">The 3D view needs JavaScript and WebGL; the pictures below show "
      "the plan.</div>\n<div id=\"sl-info\"></div>\n";
  if (!v.note.empty()) out += "<p class=\"viewer-note\">" + html_escape(v.note) + "</p>\n";
  out += "</section>\n";
}

void viewer_scripts_block(std::string& out, const ReportViewer& v) {
  out += "<script type=\"application/octet-stream\" id=\"sl-scene\">\n";
  const std::string b64 =
      io::base64_encode({reinterpret_cast<const std::uint8_t*>(v.glb.data()), v.glb.size()});
  // Lines of 16 KiB keep the page friendly to editors; the script strips the breaks.
  for (std::size_t i = 0; i < b64.size(); i += 16384) {
    out.append(b64, i, 16384);
    out += '\n';
  }
  out += "</script>\n";
  for (const std::string& js :
       {viewer_scripts::three_js(), viewer_scripts::gltf_loader_js(),
        viewer_scripts::orbit_controls_js(), viewer_scripts::report_viewer_js()}) {
    out += "<script>\n" + js + "\n</script>\n";
  }
}

void table(std::string& out, const char* caption, const std::vector<ReportRow>& rows) {
  if (rows.empty()) return;
  out += "<table><caption>";
  out += caption;
  out += "</caption>\n";
  for (const auto& r : rows) {
    out += "<tr><th>" + html_escape(r.label) + "</th><td>" + html_escape(r.value) + "</td></tr>\n";
  }
  out += "</table>\n";
}

}  // namespace

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string relative_href(std::string_view file) {
  std::string s(file);
  // A ':' before any '/' would make the browser read a scheme; a leading '/' an absolute path.
  const auto colon = s.find(':');
  const auto slash = s.find('/');
  if ((colon != std::string::npos && (slash == std::string::npos || colon < slash)) ||
      (!s.empty() && (s[0] == '/' || s[0] == '\\'))) {
    s = "./" + s;
  }
  std::string out;
  static const char* kHex = "0123456789ABCDEF";
  for (const unsigned char c : s) {
    const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '-' || c == '_' || c == '.' || c == '/' || c == '~';
    if (safe) {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

std::string report_html(const Report& report) {
  const std::string title = html_escape(report.title);
  std::string out;
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  // Nothing may be fetched except images beside the report; only the inline viewer scripts may
  // run, and only when there is a viewer.
  out +=
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
      "img-src 'self' file: data: blob:; style-src 'unsafe-inline'";
  if (report.viewer) out += "; script-src 'unsafe-inline'";
  out += "\">\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  out += "<title>Sightline report: " + title + "</title>\n<style>" + kStyle +
         (report.viewer ? kViewerStyle : "") + "</style>\n";
  out += "</head>\n<body>\n<header><h1>Sightline inspection report: " + title +
         "</h1></header>\n<main>\n";
  if (report.viewer) viewer(out, *report.viewer);
  if (!report.images.empty()) {
    out += "<section class=\"images\">\n";
    for (const auto& img : report.images) {
      const std::string cap = html_escape(img.caption.empty() ? img.file : img.caption);
      out += "<figure><img src=\"" + relative_href(img.file) + "\" alt=\"" + cap +
             "\"><figcaption>" + cap + "</figcaption></figure>\n";
    }
    out += "</section>\n";
  }
  out += "<section class=\"tables\">\n";
  table(out, "Results", report.metrics);
  table(out, "Parameters", report.parameters);
  out += "</section>\n";
  if (!report.links.empty()) {
    out += "<ul class=\"links\">\n";
    for (const auto& l : report.links) {
      out += "<li><a href=\"" + relative_href(l.href) + "\">" +
             html_escape(l.label.empty() ? l.href : l.label) + "</a></li>\n";
    }
    out += "</ul>\n";
  }
  out += "</main>\n";
  if (report.viewer) viewer_scripts_block(out, *report.viewer);
  out += "</body>\n</html>\n";
  return out;
}

void write_report_html(const std::filesystem::path& path, const Report& report) {
  io::write_file_atomically(path, report_html(report));
}

}  // namespace sightline::render
