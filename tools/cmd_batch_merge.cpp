// `sightline batch-merge SHARD_DIR... -o OUTDIR`: joins the summaries of `batch --shard` runs
// into one summary.csv, summary.json and index.html. The per-input folders stay where the
// shards wrote them; the merged index links into them.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include "core/error.hpp"
#include "tools/batch_report.hpp"
#include "tools/commands.hpp"

namespace sightline::cli {
namespace fs = std::filesystem;
namespace {

struct MergeFlags {
  std::vector<std::string> shards;
  std::string outdir;
};

int run_batch_merge(const MergeFlags& f) {
  std::vector<io::BatchRow> rows;
  std::vector<fs::path> folders;  // parallel to rows
  for (const auto& dir : f.shards) {
    const fs::path summary = fs::path(dir) / "summary.json";
    if (!fs::exists(summary)) {
      throw ParameterError("SHARD_DIR", "'" + dir + "' has no summary.json (not a batch folder)");
    }
    for (auto& r : io::read_summary_json(summary)) {
      folders.push_back(fs::path(dir) / r.name);
      rows.push_back(std::move(r));
    }
  }
  // Original input order; an input in two shards (overlapping runs) is reported once, the
  // finished copy preferred.
  std::vector<std::size_t> order(rows.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return rows[a].index < rows[b].index; });
  std::vector<io::BatchRow> merged;
  std::map<std::size_t, fs::path> folder_by_index;
  std::size_t duplicates = 0;
  for (std::size_t i : order) {
    const io::BatchRow& r = rows[i];
    if (!merged.empty() && merged.back().index == r.index && merged.back().input == r.input) {
      ++duplicates;
      if (merged.back().status == "pending" && r.status != "pending") {
        merged.back() = r;
        folder_by_index[r.index] = folders[i];
      }
      continue;
    }
    merged.push_back(r);
    folder_by_index[r.index] = folders[i];
  }
  const fs::path outdir = f.outdir;
  std::error_code ec;
  fs::create_directories(outdir, ec);
  if (ec) throw InputError(outdir.string(), "cannot create the output folder: " + ec.message());
  write_batch_summary(outdir, merged, [&](const io::BatchRow& r) {
    return folder_by_index.at(r.index);
  });

  std::size_t bad = 0, pending = 0;
  for (const auto& r : merged) {
    bad += r.status == "failed" || r.status == "timeout";
    pending += r.status == "pending";
  }
  std::cout << merged.size() << " inputs from " << f.shards.size() << " shards: " << bad
            << " failed or timed out";
  if (pending) std::cout << ", " << pending << " not finished";
  if (duplicates) std::cout << ", " << duplicates << " duplicate rows dropped";
  std::cout << "\nsummary: " << (outdir / "summary.csv").string() << "\n";
  return bad + pending > 0 ? kExitSomeFailed : kExitOk;
}

}  // namespace

void register_batch_merge(CLI::App& app, CommandRunner& runner) {
  auto f = std::make_shared<MergeFlags>();
  CLI::App* sub = app.add_subcommand("batch-merge", "Join the summaries of `batch --shard` runs");
  sub->add_option("shards", f->shards, "Output folders of the shard runs")->required();
  sub->add_option("-o,--output", f->outdir, "Folder for the merged summary and index.html")
      ->required();
  sub->footer("Exit status: 0 every input ok or partial; 3 some failed, timed out or are not "
              "finished; 2 usage error; 1 a summary could not be read or written.");
  sub->callback([&runner, f] { runner = [f] { return run_batch_merge(*f); }; });
}

}  // namespace sightline::cli
