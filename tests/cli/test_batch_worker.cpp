// Reused batch workers (issue 29, tools/plan_worker.hpp): the plans are the same as with a
// process per file, and a worker that crashes or hangs costs only its current file, which is
// planned again alone. The faults come from the test build of the executable
// (SIGHTLINE_CLI_TEST_HOOKS, tools/worker_fault.hpp); `sightline` itself has no such hook.
// Small plans (--patch-size 0.5: about 0.1 s of CPU per cube) keep the cases to a few seconds.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "tests/cli_run.hpp"
#include "tests/temp_dir.hpp"

using sightline::test::shell_quote;
using sightline::test::TempDir;
namespace fs = std::filesystem;

namespace {

// A unit cube as OBJ, offset by `x` and scaled by `s` so that files differ in content and plan.
std::string cube_obj(double x, double s = 1.0) {
  std::ostringstream o;
  for (int i = 0; i < 8; ++i) {
    o << "v " << x + s * (i & 1) << " " << s * ((i >> 1) & 1) << " " << s * ((i >> 2) & 1) << "\n";
  }
  o << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  return o.str();
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `[env] EXE batch IN -o OUT --no-render --patch-size 0.5 EXTRA`; returns the exit code.
int run_worker_batch(const std::string& exe, const std::string& env, const fs::path& in,
                     const fs::path& out, const std::string& extra) {
  const std::string cmd = "timeout 120 env " + env + " " + shell_quote(exe) + " batch " +
                          shell_quote(in.string()) + " -o " + shell_quote(out.string()) +
                          " --no-render --patch-size 0.5 " + extra + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

// summary.json's rows by input file name.
std::map<std::string, nlohmann::json> rows_by_file(const fs::path& out) {
  std::ifstream in(out / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  std::map<std::string, nlohmann::json> rows;
  for (const auto& r : summary["rows"]) {
    rows[fs::path(r["input"].get<std::string>()).filename().string()] = r;
  }
  return rows;
}

// A plan.json without its timings (timings_ms, and every key ending in _ms).
nlohmann::json without_timings(nlohmann::json j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& k = it.key();
      if (k == "timings_ms" || (k.size() > 3 && k.compare(k.size() - 3, 3, "_ms") == 0)) continue;
      out[k] = without_timings(it.value());
    }
    return out;
  }
  if (j.is_array()) {
    for (auto& v : j) v = without_timings(v);
  }
  return j;
}

// Every output file of one input's folder is the same in both runs: plan.json up to its
// timings, the other plan files byte for byte (the log and the batch record hold paths and
// times, and are left out).
void check_same_folder(const fs::path& a, const fs::path& b) {
  std::set<std::string> names_a, names_b;
  for (const auto& e : fs::directory_iterator(a)) names_a.insert(e.path().filename().string());
  for (const auto& e : fs::directory_iterator(b)) names_b.insert(e.path().filename().string());
  CHECK(names_a == names_b);
  for (const auto& n : names_a) {
    if (n == "plan.log" || n == "batch.json" || !names_b.count(n)) continue;
    INFO(a.filename().string() + "/" + n);
    if (n == "plan.json") {
      CHECK(without_timings(nlohmann::json::parse(read_text(a / n))) ==
            without_timings(nlohmann::json::parse(read_text(b / n))));
    } else {
      CHECK(read_text(a / n) == read_text(b / n));
    }
  }
}

// The row's outcome, without its time and the retry note.
std::string outcome(const nlohmann::json& row) {
  return row["status"].get<std::string>() + " | " + row["error"].get<std::string>() + " | " +
         std::to_string(row["guards"].get<int>()) + " | " +
         std::to_string(row["coverage"].get<double>());
}

}  // namespace

TEST_CASE("batch: reused workers give the plans of a process per file, and a crash costs one file",
          "[batch][cli][worker]") {
  TempDir t;
  fs::create_directories(t.path() / "in");
  t.write("in/a.obj", cube_obj(0.0));
  t.write("in/b.obj", cube_obj(3.0, 2.0));  // the worker crashes on this one
  t.write("in/bad.obj", "not a mesh\n");    // a failed job inside a worker, then more jobs
  t.write("in/c.obj", cube_obj(-2.0, 1.5));
  t.write("in/d.obj", cube_obj(5.0, 0.5));
  const fs::path alone = t.path() / "alone", reused = t.path() / "reused",
                 faulty = t.path() / "faulty";

  // A process per file, the reference.
  REQUIRE(run_worker_batch(SIGHTLINE_CLI, "", t.path() / "in", alone,
                           "--jobs 2 --files-per-worker 0") == 3);
  // One reused worker plans all five in turn (the failed input among them).
  REQUIRE(run_worker_batch(SIGHTLINE_CLI, "", t.path() / "in", reused, "--jobs 1") == 3);
  // Two workers; the one handed b.obj dies of SIGSEGV mid-job.
  REQUIRE(run_worker_batch(SIGHTLINE_CLI_TEST_HOOKS, "SIGHTLINE_TEST_WORKER_FAULT=crash:b.obj",
                           t.path() / "in", faulty, "--jobs 2 --files-per-worker 3") == 3);

  const auto ref = rows_by_file(alone);
  REQUIRE(ref.size() == 5);
  CHECK(ref.at("a.obj")["status"] == "ok");
  CHECK(ref.at("b.obj")["status"] == "ok");
  CHECK(ref.at("bad.obj")["status"] == "failed");
  for (const fs::path& run : {reused, faulty}) {
    const auto rows = rows_by_file(run);
    REQUIRE(rows.size() == 5);
    for (const auto& [file, row] : ref) {
      INFO(run.filename().string() + ": " + file);
      CHECK(outcome(rows.at(file)) == outcome(row));
      check_same_folder(alone / row["name"].get<std::string>(),
                        run / row["name"].get<std::string>());
      const std::string retried = rows.at(file)["retried"].get<std::string>();
      if (run == faulty && file == "b.obj") {
        CHECK(retried == "the reused worker crashed (SIGSEGV)");
      } else {
        CHECK(retried.empty());
      }
    }
  }
  // index.html shows it too.
  CHECK(read_text(faulty / "index.html").find("ok (retried alone)") != std::string::npos);
}

TEST_CASE("batch: a reused worker that hangs is killed at the time limit and costs one file",
          "[batch][cli][worker]") {
  TempDir t;
  fs::create_directories(t.path() / "in");
  t.write("in/a.obj", cube_obj(0.0));
  t.write("in/b.obj", cube_obj(3.0));  // the worker handed this one sleeps until killed
  t.write("in/c.obj", cube_obj(6.0));
  const fs::path out = t.path() / "out";
  // The hang ends only by the kill at 4 s; planned again alone, the cube takes well under its
  // own 2 s guard budget (and would end partial, not killed, past it).
  REQUIRE(run_worker_batch(SIGHTLINE_CLI_TEST_HOOKS, "SIGHTLINE_TEST_WORKER_FAULT=hang:b.obj",
                           t.path() / "in", out, "--jobs 2 --time-limit 4") == 0);
  const auto rows = rows_by_file(out);
  REQUIRE(rows.size() == 3);
  for (const auto& [file, row] : rows) {
    INFO(file);
    CHECK((row["status"] == "ok" || row["status"] == "partial"));
    CHECK(fs::exists(out / row["name"].get<std::string>() / "plan.json"));
    if (file == "b.obj") {
      CHECK(row["retried"] ==
            "the reused worker gave no answer within the time limit (4 s) and was killed");
    } else {
      CHECK(row["retried"] == "");
    }
  }
}
