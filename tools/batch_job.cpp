#include "tools/batch_job.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/file_hash.hpp"
#include "tools/child_process.hpp"

namespace sightline::cli {
namespace fs = std::filesystem;
std::optional<nlohmann::json> read_json_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

namespace {

constexpr const char* kJobSchema = "sightline.batch-job/1";

// The child's own explanation: its last "error: " line, else its last line.
std::string last_error(const fs::path& log) {
  std::ifstream in(log, std::ios::binary);
  std::string line, last, error;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto cr = line.rfind('\r');  // progress lines overwrite themselves
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    last = line;
    if (line.rfind("error: ", 0) == 0) error = line.substr(7);
  }
  std::string msg = error.empty() ? last : error;
  if (msg.size() > 500) msg = msg.substr(0, 500) + "...";
  return msg;
}

// Outputs of an earlier run that would be stale beside a new one (a failed rerun must not leave
// an old plan.json or thumbnail looking current). Only names this tool or the plan job write.
void remove_old_outputs(const fs::path& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    const bool ours = n == "plan.json" || n == "batch.json" || n == "guards.csv" ||
                      n == "config.toml" || n == "plan.log" || n == "report.html" ||
                      n.rfind("path.", 0) == 0 || n.rfind("view_", 0) == 0 ||
                      (n.rfind('.', 0) == 0 && n.find(".tmp-") != std::string::npos);
    if (ours && it->is_regular_file(ec)) fs::remove(it->path(), ec);
  }
}

void fill_from_plan(io::BatchRow& row, const nlohmann::json& plan) {
  row.plan_status = plan.value("status", "");
  row.status = row.plan_status == "complete" ? "ok" : "partial";
  const auto& in = plan.at("input");
  row.triangles = in.value("triangles", std::size_t{0});
  row.area = in.value("surface_area", 0.0);
  row.coverage = plan.at("coverage").value("fraction", 0.0);
  row.coverage_of_reachable = plan.at("coverage").value("fraction_of_reachable", 0.0);
  row.guards = plan.at("guards").size();
  row.unreachable_guards = plan.value("unreachable_guards", nlohmann::json::array()).size();
  row.path_length = plan.value("path_length", 0.0);
  if (row.guards == 0 && row.plan_status == "time_limit") {
    // The plan stopped itself at its share of the limit before placing a guard (a slow machine
    // or a huge first round): that is the job running out of time, not an unseeable surface.
    row.status = "timeout";
    row.error = "time limit reached before the first guard was placed";
  } else if (row.guards == 0) {
    row.status = "failed";
    row.error = row.plan_status == "no_free_space"
                    ? "no free space: no reachable position sees the surface (see the plan's "
                      "warnings: workspace, range or voxel budget)"
                    : "no reachable surface: no guard position sees any of it";
  }
}

// A number as one text whatever its spelling ("3", "3.0", "+3", "3e0" -> "3"); other text as is.
std::string canonical_value(const std::string& text) {
  std::string out;
  std::size_t begin = 0;
  // Lists of numbers ("0,0,0,1,1,1") element by element.
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    char* stop = nullptr;
    const double v = item.empty() ? 0.0 : std::strtod(item.c_str(), &stop);
    if (item.empty() || stop != item.c_str() + item.size() ||
        item.find_first_of("xX") != std::string::npos) {
      return text;  // not all numbers: compared as written
    }
    std::ostringstream s;
    s.precision(17);
    s << v;
    out += (out.empty() ? "" : ",") + s.str();
    begin = end + 1;
  }
  return out;
}

// The plan flags as values, for resume: "--max-range=3.0" and "--max-range=3" are one setting,
// and the order flags were given in does not matter (the list already holds the last value of
// each).
std::vector<std::string> canonical_parameters(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (const auto& a : args) {
    const auto eq = a.find('=');
    out.push_back(
        eq == std::string::npos ? a : a.substr(0, eq + 1) + canonical_value(a.substr(eq + 1)));
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool same_parameters(const nlohmann::json& recorded, const std::vector<std::string>& now) {
  if (!recorded.is_array()) return false;
  std::vector<std::string> old;
  for (const auto& a : recorded) {
    if (!a.is_string()) return false;
    old.push_back(a.get<std::string>());
  }
  return canonical_parameters(old) == canonical_parameters(now);
}

}  // namespace

io::BatchRow run_batch_job(const BatchInput& input, const BatchJobSettings& s, BatchJobCost* cost) {
  io::BatchRow row;
  row.index = input.index;
  row.input = input.path.string();
  row.name = input.name;
  const fs::path dir = s.outdir / input.name;
  const fs::path plan_file = dir / "plan.json", job_file = dir / "batch.json";

  std::string hash;
  try {
    hash = io::hash_to_hex(io::hash_file(input.path));
  } catch (const Error&) {
    // Unreadable: the child reports why, in the same words as `sightline plan` would.
  }

  if (!s.force && !hash.empty() && fs::exists(plan_file)) {
    const auto old = read_json_file(job_file);
    if (old && old->value("schema", "") == kJobSchema && old->value("hash", "") == hash &&
        old->value("version", "") == SIGHTLINE_VERSION_STRING &&
        same_parameters(old->value("parameters", nlohmann::json()), s.parameters) &&
        old->contains("row")) {
      try {
        io::BatchRow reused = io::row_from_json(old->at("row"), job_file.string());
        reused.index = row.index;
        reused.input = row.input;
        reused.name = row.name;
        reused.skipped = true;
        return reused;
      } catch (const Error&) {
        // Unusable record: plan again.
      }
    }
  }

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    row.status = "failed";
    row.error = "cannot create " + dir.string() + ": " + ec.message();
    return row;
  }
  remove_old_outputs(dir);

  std::vector<std::string> args{"plan", "-o", dir.string()};
  args.insert(args.end(), s.parameters.begin(), s.parameters.end());
  args.push_back("--threads=" + std::to_string(s.threads));
  // "--" ends the flags, so an input named like a flag ("-x.obj") stays an input.
  args.push_back("--");
  args.push_back(input.path.string());
  const fs::path log = dir / "plan.log";
  std::optional<ChildOutcome> reused;
  if (s.worker) {
    reused = s.worker->run(args, log, s.time_limit_s, s.grace_s, row.retried);
    // A lost worker may have left half-written outputs: this input starts again, alone.
    if (!reused) remove_old_outputs(dir);
  }
  const ChildOutcome child = reused ? *reused : run_self(args, log, s.time_limit_s, s.grace_s);
  row.seconds = child.seconds;
  if (cost) *cost = {child.cpu_seconds, child.peak_rss_bytes};

  using Kind = ChildOutcome::Kind;
  if (child.kind == Kind::NotStarted) {
    row.status = "failed";
    row.error = child.error;
  } else if (child.kind == Kind::TimedOut) {
    row.status = "timeout";
    char text[96];
    std::snprintf(text, sizeof text, "killed after %.1f s (time limit %g s)", child.seconds,
                  s.time_limit_s);
    row.error = text;
  } else if (child.kind == Kind::Signaled) {
    row.status = "failed";
    row.error = "crashed (" + signal_name(child.code) + ")";
    const std::string said = last_error(log);
    if (!said.empty()) row.error += ": " + said;
  } else if (child.code != 0) {
    row.status = "failed";
    row.error = child.code == 127 ? "could not run `sightline plan`" : last_error(log);
    if (row.error.empty()) row.error = "plan failed (exit " + std::to_string(child.code) + ")";
  } else {
    const auto plan = read_json_file(plan_file);
    try {
      if (!plan) throw std::runtime_error("plan.json is missing or unreadable");
      fill_from_plan(row, *plan);
    } catch (const std::exception& e) {
      row.status = "failed";
      row.error = std::string("plan finished without a usable plan.json: ") + e.what();
    }
  }

  nlohmann::ordered_json record;
  record["schema"] = kJobSchema;
  record["input"] = row.input;
  record["hash"] = hash;
  record["version"] = SIGHTLINE_VERSION_STRING;
  record["parameters"] = s.parameters;
  record["row"] = io::row_to_json(row);
  try {
    io::write_file_atomically(
        job_file, record.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  } catch (const Error& e) {
    // The row still reaches the summary; only the resume record is lost.
    std::fprintf(stderr, "warning: %s\n", e.what());
  }
  return row;
}

}  // namespace sightline::cli
