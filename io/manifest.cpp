#include "io/manifest.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace sightline::io {
namespace {

std::string trim_blanks(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

struct CsvRecord {
  std::size_t line = 0;
  std::vector<std::string> cells;
};

// Splits the whole text into records; a quoted cell may span lines.
std::vector<CsvRecord> parse_csv(const std::string& text, const std::string& file) {
  std::vector<CsvRecord> out;
  CsvRecord rec;
  std::string cell;
  bool quoted = false, cell_was_quoted = false;
  std::size_t line = 1;
  rec.line = 1;
  auto end_record = [&] {
    rec.cells.push_back(cell_was_quoted ? cell : trim_blanks(cell));
    const bool blank = rec.cells.size() == 1 && rec.cells[0].empty() && !cell_was_quoted;
    const bool comment = !rec.cells.empty() && !cell_was_quoted && !rec.cells[0].empty() &&
                         rec.cells[0][0] == '#';
    if (!blank && !comment) out.push_back(std::move(rec));
    rec = CsvRecord{};
    rec.line = line;
    cell.clear();
    cell_was_quoted = false;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        cell += c;
      }
    } else if (c == '"' && trim_blanks(cell).empty()) {
      quoted = true;
      cell_was_quoted = true;
      cell.clear();
    } else if (c == ',') {
      rec.cells.push_back(cell_was_quoted ? cell : trim_blanks(cell));
      cell.clear();
      cell_was_quoted = false;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      ++line;
      end_record();
    } else {
      cell += c;
    }
  }
  if (quoted) throw InputError(file, "unterminated quote (opened before line " +
                                         std::to_string(line) + ")");
  if (!cell.empty() || !rec.cells.empty() || cell_was_quoted) end_record();
  return out;
}

}  // namespace

Manifest read_manifest(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(name, "cannot be opened for reading");
  std::stringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // spreadsheet programs add a BOM
  const auto records = parse_csv(text, name);
  if (records.empty()) throw InputError(name, "empty manifest (expected a header with 'path')");

  Manifest m;
  for (std::string col : records[0].cells) {
    for (char& c : col) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (std::find(m.columns.begin(), m.columns.end(), col) != m.columns.end()) {
      throw InputError(name, "column '" + col + "' appears twice in the header");
    }
    m.columns.push_back(col);
  }
  const auto path_it = std::find(m.columns.begin(), m.columns.end(), "path");
  if (path_it == m.columns.end()) {
    throw InputError(name, "the header (line " + std::to_string(records[0].line) +
                               ") has no 'path' column");
  }
  const auto path_col = static_cast<std::size_t>(path_it - m.columns.begin());
  const std::filesystem::path base = file.parent_path();
  for (std::size_t r = 1; r < records.size(); ++r) {
    const CsvRecord& rec = records[r];
    if (rec.cells.size() > m.columns.size()) {
      throw InputError(name, "line " + std::to_string(rec.line) + " has " +
                                 std::to_string(rec.cells.size()) + " cells, the header " +
                                 std::to_string(m.columns.size()));
    }
    ManifestRow row;
    row.line = rec.line;
    row.path_text = path_col < rec.cells.size() ? rec.cells[path_col] : "";
    if (row.path_text.empty()) {
      throw InputError(name, "line " + std::to_string(rec.line) + " has an empty path");
    }
    const std::filesystem::path p(row.path_text);
    row.path = p.is_absolute() || base.empty() ? p : base / p;
    for (std::size_t c = 0; c < rec.cells.size(); ++c) {
      if (c != path_col && !rec.cells[c].empty()) row.values.emplace_back(m.columns[c], rec.cells[c]);
    }
    m.rows.push_back(std::move(row));
  }
  return m;
}

}  // namespace sightline::io
