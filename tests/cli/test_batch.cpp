// `sightline batch`: one row per input with the right status, exit codes (0 all good, 3 some
// failed, 2 usage), resume, shards + batch-merge, hostile names, manifests, time limits.
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <thread>
#include <vector>
#include <sstream>

#include "io/batch_summary.hpp"
#include "io/manifest.hpp"
#include "io/mesh_formats.hpp"
#include "tests/cli_run.hpp"
#include "tests/file_text.hpp"
#include "tests/temp_dir.hpp"

using sightline::test::CliResult;
using sightline::test::run_cli;
using sightline::test::shell_quote;
using sightline::test::TempDir;
namespace fs = std::filesystem;

namespace {

// The same cube as ASCII STL (12 outward triangles).
std::string cube_stl() {
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  auto v = [](int i) {
    return std::to_string(i & 1) + " " + std::to_string((i >> 1) & 1) + " " + std::to_string((i >> 2) & 1);
  };
  std::string s = "solid cube\n";
  for (const auto& f : q) {
    for (const auto& t : {std::array<int, 3>{f[0], f[1], f[2]}, std::array<int, 3>{f[0], f[2], f[3]}}) {
      s += " facet normal 0 0 0\n  outer loop\n";
      for (int i : t) s += "   vertex " + v(i) + "\n";
      s += "  endloop\n endfacet\n";
    }
  }
  return s + "endsolid cube\n";
}

// status by input file name
std::map<std::string, std::string> statuses(const nlohmann::json& summary) {
  std::map<std::string, std::string> out;
  for (const auto& r : summary["rows"]) {
    out[fs::path(r["input"].get<std::string>()).filename().string()] = r["status"];
  }
  return out;
}

std::vector<bool> skipped_flags(const fs::path& out) {
  std::vector<bool> flags;
  const auto summary = sightline::test::read_json(out / "summary.json");
  for (const auto& r : summary["rows"]) flags.push_back(r["skipped"].get<bool>());
  return flags;
}

std::string batch(const fs::path& out, const std::string& inputs) {
  return "batch " + inputs + " -o " + shell_quote(out.string()) + " --no-render --jobs 2";
}

}  // namespace

TEST_CASE("batch: one row per input with failures isolated and exit 3", "[batch][cli]") {
  TempDir t;
  fs::create_directories(t.path() / "in" / "sub");
  t.write("in/cube.obj", sightline::test::cube_obj());
  t.write("in/cube.stl", cube_stl());
  t.write("in/sub/cube2.obj", sightline::test::cube_obj(3.0));
  t.write("in/empty.obj", "");
  t.write("in/garbage.obj", "this is not a mesh\n\x01\x02\x03 f 9 9 9\n");
  fs::copy_file("/usr/share/assimp/models/invalid/malformed.obj", t.path() / "in" / "malformed.obj");
  t.write("in/readme.txt", "not a mesh");        // not a mesh extension: skipped
  t.write("in/.hidden.obj", sightline::test::cube_obj());  // hidden: skipped
  const fs::path out = t.path() / "out";

  const auto r = run_cli(batch(out, shell_quote((t.path() / "in").string())), false);
  CHECK(r.exit_code == 3);
  const auto summary = sightline::test::read_json(out / "summary.json");
  REQUIRE(summary["rows"].size() == 6);
  const auto s = statuses(summary);
  CHECK(s.at("cube.obj") == "ok");
  CHECK(s.at("cube.stl") == "ok");
  CHECK(s.at("cube2.obj") == "ok");
  CHECK(s.at("empty.obj") == "failed");
  CHECK(s.at("garbage.obj") == "failed");
  CHECK(s.at("malformed.obj") == "failed");
  for (const auto& row : summary["rows"]) {
    const fs::path dir = out / row["name"].get<std::string>();
    if (row["status"] == "ok") {
      CHECK(fs::exists(dir / "plan.json"));
      CHECK(row["guards"].get<int>() > 0);
      CHECK(row["triangles"] == 12);
      CHECK(row["error"] == "");
    } else {
      CHECK_FALSE(fs::exists(dir / "plan.json"));
      CHECK_FALSE(row["error"].get<std::string>().empty());
    }
  }
  CHECK(fs::exists(out / "sub__cube2.obj" / "plan.json"));
  // summary.csv: header + one line per input
  const std::string csv = sightline::test::read_text(out / "summary.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 7);
  CHECK(csv.rfind("input,name,status,error,triangles,area,coverage,", 0) == 0);
  CHECK(sightline::test::read_text(out / "index.html").find("class=\"failed\"") !=
        std::string::npos);
}

TEST_CASE("batch: all good exits 0 and a rerun reuses unchanged inputs", "[batch][cli]") {
  TempDir t;
  fs::create_directories(t.path() / "in");
  t.write("in/a.obj", sightline::test::cube_obj());
  t.write("in/b.stl", cube_stl());
  const fs::path out = t.path() / "out";
  const std::string cmd = batch(out, shell_quote((t.path() / "in").string()));
  REQUIRE(run_cli(cmd, false).exit_code == 0);
  const auto mtime = fs::last_write_time(out / "a.obj" / "plan.json");
  const auto job = sightline::test::read_json(out / "a.obj" / "batch.json");
  CHECK(job["hash"].get<std::string>().size() == 16);
  CHECK_FALSE(job["parameters"].empty());

  // Unchanged: both reused, nothing rewritten.
  REQUIRE(run_cli(cmd, false).exit_code == 0);
  CHECK(skipped_flags(out) == std::vector<bool>{true, true});
  CHECK(fs::last_write_time(out / "a.obj" / "plan.json") == mtime);

  // An edited file is planned again, the other still reused.
  t.write("in/a.obj", sightline::test::cube_obj(1.0));
  REQUIRE(run_cli(cmd, false).exit_code == 0);
  CHECK(skipped_flags(out) == std::vector<bool>{false, true});

  // Changed parameters and --force redo everything.
  REQUIRE(run_cli(cmd + " --max-range 5", false).exit_code == 0);
  CHECK(skipped_flags(out) == std::vector<bool>{false, false});
  REQUIRE(run_cli(cmd + " --max-range 5 --force", false).exit_code == 0);
  CHECK(skipped_flags(out) == std::vector<bool>{false, false});
  CHECK(sightline::test::read_json(out / "b.stl" / "plan.json")["constraints"]["max_range"] ==
        Approx(5.0));
}

TEST_CASE("batch: shards 1/2 and 2/2 cover every input once and batch-merge joins them", "[batch][cli]") {
  TempDir t;
  fs::create_directories(t.path() / "in");
  for (int i = 0; i < 5; ++i)
    t.write("in/c" + std::to_string(i) + ".obj", sightline::test::cube_obj(i));
  const std::string in = shell_quote((t.path() / "in").string());
  REQUIRE(run_cli(batch(t.path() / "s1", in) + " --shard 1/2", false).exit_code == 0);
  REQUIRE(run_cli(batch(t.path() / "s2", in) + " --shard 2/2", false).exit_code == 0);
  std::multiset<std::string> seen;
  std::set<std::size_t> indices;
  for (const char* s : {"s1", "s2"}) {
    const auto shard = sightline::test::read_json(t.path() / s / "summary.json");
    for (const auto& row : shard["rows"]) {
      seen.insert(row["input"].get<std::string>());
      indices.insert(row["index"].get<std::size_t>());
    }
  }
  CHECK(seen.size() == 5);
  CHECK(std::set<std::string>(seen.begin(), seen.end()).size() == 5);
  CHECK(indices == std::set<std::size_t>{0, 1, 2, 3, 4});

  const auto m = run_cli("batch-merge " + shell_quote((t.path() / "s1").string()) + " " +
                             shell_quote((t.path() / "s2").string()) + " -o " +
                             shell_quote((t.path() / "all").string()),
                         false);
  CHECK(m.exit_code == 0);
  const auto merged = sightline::test::read_json(t.path() / "all" / "summary.json");
  REQUIRE(merged["rows"].size() == 5);
  for (std::size_t i = 0; i < 5; ++i) CHECK(merged["rows"][i]["index"] == i);
  // The merged index links into the shard folders.
  CHECK(sightline::test::read_text(t.path() / "all" / "index.html").find("../s2/") !=
        std::string::npos);

  CHECK(run_cli(batch(t.path() / "s3", in) + " --shard 3/2", true).exit_code == 2);
  CHECK(run_cli(batch(t.path() / "s3", in) + " --shard x", true).exit_code == 2);
}

TEST_CASE("batch: hostile names stay inside OUTDIR and are escaped in index.html", "[batch][cli]") {
  TempDir t;
  fs::create_directories(t.path() / "data" / "m" / "n");
  const fs::path evil =
      t.write("data/..__evil<img src=x onerror=alert(1)>.obj", sightline::test::cube_obj());
  t.write("x.obj", sightline::test::cube_obj(2.0));  // reached from the manifest as ../../../x.obj
  t.write("data/-rf.obj", sightline::test::cube_obj(4.0));
  t.write("data/m/n/list.csv",
          "path,max_range\n../../../x.obj,7\n\"../../-rf.obj\",\n");
  const fs::path out = t.path() / "data" / "out";
  const auto r = run_cli(batch(out, shell_quote(evil.string()) + " " +
                                        shell_quote((t.path() / "data/m/n/list.csv").string())),
                         false);
  CHECK(r.exit_code == 0);
  const auto summary = sightline::test::read_json(out / "summary.json");
  REQUIRE(summary["rows"].size() == 3);
  for (const auto& row : summary["rows"]) {
    const std::string name = row["name"];
    CHECK(row["status"] == "ok");
    CHECK(name.find('/') == std::string::npos);
    CHECK(name.find("..") == std::string::npos);
    CHECK(name[0] != '.');
    CHECK(name[0] != '-');
    CHECK(fs::exists(out / name / "plan.json"));
  }
  // Nothing was written beside OUTDIR or above it.
  std::set<std::string> top;
  for (const auto& e : fs::directory_iterator(t.path())) top.insert(e.path().filename().string());
  CHECK(top == std::set<std::string>{"data", "x.obj"});
  std::set<std::string> data;
  for (const auto& e : fs::directory_iterator(t.path() / "data")) data.insert(e.path().filename().string());
  CHECK(data.size() == 4);  // the evil file, -rf.obj, m, out
  // The manifest's per-file value reached its plan.
  bool found = false;
  for (const auto& row : summary["rows"]) {
    if (fs::path(row["input"].get<std::string>()).filename() == "x.obj") {
      found = true;
      CHECK(sightline::test::read_json(out / row["name"].get<std::string>() /
                                       "plan.json")["constraints"]["max_range"] == Approx(7.0));
    }
  }
  CHECK(found);
  const std::string html = sightline::test::read_text(out / "index.html");
  CHECK(html.find("<img src=x") == std::string::npos);
  CHECK(html.find("&lt;img src=x onerror=alert(1)&gt;") != std::string::npos);
}

TEST_CASE("batch: manifests with unknown columns and missing inputs are usage errors", "[batch][cli]") {
  TempDir t;
  t.write("a.obj", sightline::test::cube_obj());
  const auto bad = t.write("bad.csv", "path,colour\na.obj,red\n");
  CHECK(run_cli(batch(t.path() / "o1", shell_quote(bad.string())), true).exit_code == 2);
  const auto nopath = t.write("nopath.csv", "file\na.obj\n");
  CHECK(run_cli(batch(t.path() / "o2", shell_quote(nopath.string())), true).exit_code == 2);
  CHECK(run_cli(batch(t.path() / "o3", shell_quote((t.path() / "missing").string())), true).exit_code == 2);
  CHECK(run_cli(batch(t.path() / "o4", shell_quote(t.path().string())) + " --max-range -1", true)
            .exit_code == 2);
}

// A planar face with `corners` corners on a circle, as OBJ: assimp's ear clipping is quadratic
// in the corner count, so loading it keeps a plan busy for seconds before any time check.
std::string many_cornered_face_obj(int corners) {
  std::ostringstream s;
  s.precision(9);
  for (int i = 0; i < corners; ++i) {
    const double a = 6.283185307179586 * i / corners;
    s << "v " << std::cos(a) << " " << std::sin(a) << " 0\n";
  }
  s << "f";
  for (int i = 1; i <= corners; ++i) s << " " << i;
  return s.str() + "\n";
}

// The pid of a running process one of whose arguments contains `needle`, or 0.
pid_t find_process_with_argument(const std::string& needle) {
  std::error_code ec;
  for (fs::directory_iterator it("/proc", ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(it->path() / "cmdline", std::ios::binary);
    std::string arg;
    while (std::getline(in, arg, '\0')) {
      if (arg.find(needle) != std::string::npos) return static_cast<pid_t>(std::stol(name));
    }
  }
  return 0;
}

TEST_CASE("batch: a job past --time-limit is killed and the others finish", "[batch][cli]") {
  TempDir t;
  fs::create_directories(t.path() / "in");
  t.write("in/a.obj", sightline::test::cube_obj());
  t.write("in/b.obj", sightline::test::cube_obj(1.0));
  t.write("in/heavy.obj", many_cornered_face_obj(30000));
  const fs::path out = t.path() / "out";
  // The heavy job is frozen (SIGSTOP) as soon as it runs, so it cannot finish however fast the
  // machine is: only the batch's kill can end it. Its slow load gives the test time to find it.
  // A process per file (--files-per-worker 0): the job is found by its command line (a reused
  // worker's jobs come over its stdin; tests/cli/test_batch_worker.cpp hangs one).
  // The limit leaves the cubes (about 3 s each under sanitizers, two at once) room on a loaded
  // machine; the frozen job costs wall time only. Patches of 0.25 m keep the cubes' plans small
  // (about 50k active voxels of free space, 6 guards) whatever the defaults cost, so
  // that only the frozen job can reach the limit.
  const double limit = 12;
  CliResult r;
  std::thread batch_thread([&] {
    r = run_cli(batch(out, shell_quote((t.path() / "in").string())) +
                    " --patch-size 0.25 --time-limit 12 --files-per-worker 0",
                false);
  });
  const std::string needle = (out / "heavy").string();
  pid_t heavy = 0;
  for (int i = 0; i < 20000 && heavy == 0; ++i) {
    heavy = find_process_with_argument(needle);
    if (heavy == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (heavy != 0) ::kill(heavy, SIGSTOP);
  batch_thread.join();
  REQUIRE(heavy != 0);
  CHECK(r.exit_code == 3);
  const auto summary = sightline::test::read_json(out / "summary.json");
  const auto s = statuses(summary);
  CHECK(s.at("a.obj") == "ok");
  CHECK(s.at("b.obj") == "ok");
  CHECK(s.at("heavy.obj") == "timeout");
  for (const auto& row : summary["rows"]) {
    if (row["status"] == "timeout") {
      CHECK(row["error"].get<std::string>().find("killed after") != std::string::npos);
      CHECK(row["seconds"].get<double>() >= limit);  // not before the limit
    }
  }
}

TEST_CASE("manifest CSV: quotes and CRLF and BOM and comments and relative paths", "[batch]") {
  TempDir t;
  fs::create_directories(t.path() / "m");
  const auto file = t.write("m/list.csv",
                            "\xEF\xBB\xBFPath , Max_Range,units\r\n"
                            "# a comment\r\n"
                            "a.obj,5,\r\n"
                            "\r\n"
                            "\"b, \"\"quoted\"\".stl\",,mm\r\n"
                            "/abs/c.ply\n");
  const auto m = sightline::io::read_manifest(file);
  CHECK(m.columns == std::vector<std::string>{"path", "max_range", "units"});
  REQUIRE(m.rows.size() == 3);
  CHECK(m.rows[0].path == t.path() / "m" / "a.obj");
  CHECK(m.rows[0].values == std::vector<std::pair<std::string, std::string>>{{"max_range", "5"}});
  CHECK(m.rows[1].path_text == "b, \"quoted\".stl");
  CHECK(m.rows[1].values == std::vector<std::pair<std::string, std::string>>{{"units", "mm"}});
  CHECK(m.rows[2].path == fs::path("/abs/c.ply"));
  CHECK(m.rows[2].line == 6);
  CHECK_THROWS(sightline::io::read_manifest(t.write("bad.csv", "path\n\"open\n")));
  CHECK_THROWS(sightline::io::read_manifest(t.write("wide.csv", "path\na.obj,1\n")));
}

TEST_CASE("mesh file names come from assimp's importers", "[batch]") {
  using sightline::io::is_mesh_file_name;
  const auto ext = sightline::io::mesh_file_extensions();
  CHECK(std::find(ext.begin(), ext.end(), "obj") != ext.end());
  CHECK(std::find(ext.begin(), ext.end(), "geojson") != ext.end());
  CHECK(is_mesh_file_name("a/B.OBJ"));
  CHECK(is_mesh_file_name("x.mesh.xml"));
  CHECK(is_mesh_file_name("plan.wkt"));
  CHECK_FALSE(is_mesh_file_name("notes.txt"));
  CHECK_FALSE(is_mesh_file_name("texture.png"));
  CHECK_FALSE(is_mesh_file_name("walk.bvh"));
  CHECK_FALSE(is_mesh_file_name("config.xml"));
  CHECK_FALSE(is_mesh_file_name(".obj"));
  CHECK(sightline::io::html_escape("<a href='x'>&\"") == "&lt;a href=&#39;x&#39;&gt;&amp;&quot;");
}
