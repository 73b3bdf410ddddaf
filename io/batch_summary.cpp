#include "io/batch_summary.hpp"

#include <cctype>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"

namespace sightline::io {
namespace {

using ojson = nlohmann::ordered_json;

std::string dump(const ojson& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

// Percent-encodes all but unreserved characters and '/', so any folder name is a safe href.
std::string url_path(const std::string& s) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~' || c == '/') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

// Escaped text with control characters blanked (a file name may hold any byte but '/' and NUL;
// browsers show invalid UTF-8 as U+FFFD by themselves).
std::string html_text(const std::string& s) {
  std::string clean = s;
  for (char& c : clean) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return html_escape(clean);
}

}  // namespace

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

ojson row_to_json(const BatchRow& r) {
  return {{"index", r.index},
          {"input", r.input},
          {"name", r.name},
          {"status", r.status},
          {"error", r.error},
          {"plan_status", r.plan_status},
          {"triangles", r.triangles},
          {"area", r.area},
          {"coverage", r.coverage},
          {"coverage_of_reachable", r.coverage_of_reachable},
          {"guards", r.guards},
          {"unreachable_guards", r.unreachable_guards},
          {"path_length", r.path_length},
          {"seconds", r.seconds},
          {"skipped", r.skipped},
          {"retried", r.retried}};
}

BatchRow row_from_json(const nlohmann::json& j, const std::string& origin) {
  try {
    BatchRow r;
    r.index = j.at("index").get<std::size_t>();
    r.input = j.at("input").get<std::string>();
    r.name = j.at("name").get<std::string>();
    r.status = j.at("status").get<std::string>();
    r.error = j.value("error", "");
    r.plan_status = j.value("plan_status", "");
    r.triangles = j.value("triangles", std::size_t{0});
    r.area = j.value("area", 0.0);
    r.coverage = j.value("coverage", 0.0);
    r.coverage_of_reachable = j.value("coverage_of_reachable", 0.0);
    r.guards = j.value("guards", std::size_t{0});
    r.unreachable_guards = j.value("unreachable_guards", std::size_t{0});
    r.path_length = j.value("path_length", 0.0);
    r.seconds = j.value("seconds", 0.0);
    r.skipped = j.value("skipped", false);
    r.retried = j.value("retried", "");
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(origin, std::string("malformed batch row: ") + e.what());
  }
}

std::string summary_to_csv(const std::vector<BatchRow>& rows) {
  std::string out =
      "input,name,status,error,triangles,area,coverage,coverage_of_reachable,guards,"
      "unreachable_guards,path_length,seconds,skipped\n";
  for (const auto& r : rows) {
    out += csv_cell(r.input) + "," + csv_cell(r.name) + "," + r.status + "," + csv_cell(r.error) +
           "," + std::to_string(r.triangles) + "," + number(r.area) + "," + number(r.coverage) +
           "," + number(r.coverage_of_reachable) + "," + std::to_string(r.guards) + "," +
           std::to_string(r.unreachable_guards) + "," + number(r.path_length) + "," +
           number(r.seconds) + "," + (r.skipped ? "true" : "false") + "\n";
  }
  return out;
}

std::string summary_to_json(const std::vector<BatchRow>& rows) {
  std::map<std::string, std::size_t> counts;
  ojson list = ojson::array();
  for (const auto& r : rows) {
    ++counts[r.status];
    list.push_back(row_to_json(r));
  }
  ojson j;
  j["schema"] = "sightline.batch/1";
  j["total"] = rows.size();
  j["counts"] = counts;
  j["rows"] = std::move(list);
  return dump(j);
}

std::vector<BatchRow> read_summary_json(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "cannot be opened for reading");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("schema", "") != "sightline.batch/1" || !j.contains("rows") ||
      !j["rows"].is_array()) {
    throw InputError(file.string(), "not a sightline batch summary (schema sightline.batch/1)");
  }
  std::vector<BatchRow> rows;
  for (const auto& r : j["rows"]) rows.push_back(row_from_json(r, file.string()));
  return rows;
}

std::string summary_to_html(const std::vector<HtmlRow>& rows, const std::string& title) {
  std::map<std::string, std::size_t> counts;
  for (const auto& h : rows) ++counts[h.row.status];
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>"
    << html_text(title) << "</title>\n<style>\n"
    << "body{font-family:sans-serif;margin:1em}table{border-collapse:collapse}"
    << "th,td{border:1px solid #ccc;padding:3px 6px;text-align:left;vertical-align:middle}"
    << "th{background:#eee;cursor:pointer;user-select:none}th:after{content:' \\2195';color:#999}"
    << "td.n{text-align:right}img{max-width:120px;max-height:90px}"
    << "tr.failed td,tr.timeout td{background:#fdd}tr.partial td{background:#ffe}"
    << "tr.pending td{color:#888}.err{color:#a00;max-width:30em;word-break:break-word}\n"
    << "</style></head><body>\n<h1>" << html_text(title) << "</h1>\n<p>" << rows.size()
    << " inputs:";
  for (const auto& [status, n] : counts) s << " " << n << " " << html_text(status) << ";";
  s << "</p>\n<table id=\"t\"><thead><tr>"
    << "<th>#</th><th>view</th><th>input</th><th>status</th><th>error</th><th>triangles</th>"
    << "<th>area</th><th>coverage</th><th>guards</th><th>path length</th><th>seconds</th>"
    << "</tr></thead><tbody>\n";
  for (const auto& h : rows) {
    const BatchRow& r = h.row;
    const bool done = r.status == "ok" || r.status == "partial";
    const std::string folder = url_path(h.folder);
    s << "<tr class=\"" << html_text(r.status) << "\"><td class=\"n\">" << r.index + 1
      << "</td><td>";
    if (done && h.thumbnail) {
      s << "<img loading=\"lazy\" alt=\"\" src=\"" << folder << "/view_iso.png\">";
    }
    s << "</td><td>";
    const std::string target = h.report ? "/report.html" : done ? "/plan.json" : "/plan.log";
    s << "<a href=\"" << folder << html_escape(target) << "\">" << html_text(r.input) << "</a>";
    s << "</td><td>" << html_text(r.status) << (r.skipped ? " (reused)" : "")
      << (r.retried.empty() ? "" : " (retried alone)") << "</td><td class=\"err\">"
      << html_text(r.error) << "</td>";
    auto num = [&](double v, int digits) {
      char text[40];
      std::snprintf(text, sizeof text, "%.*f", digits, v);
      s << "<td class=\"n\" data-v=\"" << number(v) << "\">" << (done ? text : "") << "</td>";
    };
    s << "<td class=\"n\" data-v=\"" << r.triangles << "\">" << (done ? std::to_string(r.triangles) : "")
      << "</td>";
    num(r.area, 3);
    num(100.0 * r.coverage, 1);
    s << "<td class=\"n\" data-v=\"" << r.guards << "\">" << (done ? std::to_string(r.guards) : "")
      << "</td>";
    num(r.path_length, 2);
    num(r.seconds, 2);
    s << "</tr>\n";
  }
  // Click a header to sort by it; again to reverse. Cells with data-v sort numerically.
  s << "</tbody></table>\n<script>\n"
    << "(function(){var t=document.getElementById('t'),dir={};\n"
    << "t.tHead.rows[0].querySelectorAll('th').forEach(function(th,c){th.onclick=function(){\n"
    << "var b=t.tBodies[0],rs=Array.prototype.slice.call(b.rows),d=dir[c]=-(dir[c]||-1);\n"
    << "function key(r){var x=r.cells[c],v=x.getAttribute('data-v');"
    << "return v!==null?parseFloat(v):(c===0?parseFloat(x.textContent):x.textContent.toLowerCase());}\n"
    << "rs.sort(function(a,e){var p=key(a),q=key(e);return (p<q?-1:p>q?1:0)*d;});\n"
    << "rs.forEach(function(r){b.appendChild(r);});};});})();\n"
    << "</script>\n</body></html>\n";
  return s.str();
}

}  // namespace sightline::io
