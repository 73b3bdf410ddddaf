#include "tools/batch_report.hpp"

#include "io/atomic_file.hpp"

namespace sightline::cli {
namespace fs = std::filesystem;

void write_batch_summary(const fs::path& outdir, const std::vector<io::BatchRow>& rows,
                         const std::function<fs::path(const io::BatchRow&)>& folder_of) {
  const fs::path base = fs::absolute(outdir).lexically_normal();
  std::vector<io::HtmlRow> html;
  html.reserve(rows.size());
  for (const auto& r : rows) {
    io::HtmlRow h;
    h.row = r;
    const fs::path folder = folder_of(r);
    std::error_code ec;
    h.folder = fs::absolute(folder).lexically_normal().lexically_relative(base).generic_string();
    if (h.folder.empty()) h.folder = folder.generic_string();
    // The renderer (when built and not disabled) leaves these beside plan.json.
    h.thumbnail = fs::exists(folder / "view_iso.png", ec);
    h.report = fs::exists(folder / "report.html", ec);
    html.push_back(std::move(h));
  }
  // index.html last: it links files the other two describe.
  io::write_file_atomically(outdir / "summary.csv", io::summary_to_csv(rows));
  io::write_file_atomically(outdir / "summary.json", io::summary_to_json(rows));
  io::write_file_atomically(outdir / "index.html",
                            io::summary_to_html(html, "Sightline batch: " + outdir.string()));
}

}  // namespace sightline::cli
