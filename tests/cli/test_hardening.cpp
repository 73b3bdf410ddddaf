// Hardening II (issue 30) through the CLI: coordinates beyond the limit refused by file and row
// before they reach Embree (the 2e18 viewpoint used to abort with exit 134), viewpoint files
// without viewpoints, export limits, an OBJ vertex named by the file's own numbering.
#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/cli_run.hpp"
#include "tests/file_text.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;

namespace {

// A closed unit cube, outward-wound (vertices 1..8 in OBJ numbering).
const char* kCube =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
    "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

std::string q(const std::filesystem::path& p) {
  return test::shell_quote(p.string());
}

test::CliResult audit(const test::TempDir& dir, const std::string& csv) {
  const auto mesh = dir.write("cube.obj", kCube);
  const auto views = dir.write("views.csv", csv);
  return test::run_cli("audit " + q(mesh) + " --viewpoints " + q(views) + " --points 500", true);
}

}  // namespace

TEST_CASE("a viewpoint beyond the coordinate limit is refused by file and line",
          "[cli][hardening]") {
  test::TempDir dir;
  // The crash regression: 2e18 aborted inside Embree (exit 134); 1e18 was accepted.
  for (const char* x : {"2e18", "1e18", "-1.5e15"}) {
    const auto r = audit(dir, std::string("x,y,z\n2,0.5,0.5\n") + x + ",0.5,0.5\n");
    CAPTURE(x, r.output);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output,
               Catch::Contains("views.csv: line 3") && Catch::Contains("beyond +-1e15 m"));
  }
  const auto ok = audit(dir, "9e14,0.5,0.5\n2,0.5,0.5\n");  // within the limit: audited
  CHECK(ok.exit_code == 0);
}

TEST_CASE("a viewpoint file without viewpoints is an error, a bad first row is not a header",
          "[cli][hardening]") {
  test::TempDir dir;
  for (const char* text : {"", "x,y,z\n", "# only a comment\n\n"}) {
    const auto r = audit(dir, text);
    CAPTURE(text, r.output);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Catch::Contains("views.csv: no viewpoints"));
  }
  const auto bad = audit(dir, "abc,0.5,0.5\n2,0.5,0.5\n");
  CHECK(bad.exit_code == 1);
  CHECK_THAT(bad.output, Catch::Contains("views.csv: line 1: field 1 ('abc') is not a number"));
  const auto header = audit(dir, "X, Y, Z\n2,0.5,0.5\n");  // a header: no field is a number
  CHECK(header.exit_code == 0);
}

TEST_CASE("a plan.json point beyond the coordinate limit is refused by field", "[cli][hardening]") {
  test::TempDir dir;
  const auto mesh = dir.write("cube.obj", kCube);
  const auto out = dir.path() / "p";
  REQUIRE(test::run_cli("plan " + q(mesh) + " -o " + q(out) +
                            " --no-render --quiet --max-range 3 --patch-size 0.5",
                        true, 120)
              .exit_code == 0);
  std::ifstream in(out / "plan.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The first guard's position [x, ...] -> [1e300, ...].
  const auto at = text.find("\"position\"");
  REQUIRE(at != std::string::npos);
  const auto open = text.find('[', at);
  text.replace(open + 1, text.find(',', open) - open - 1, "1e300");
  const auto bad = dir.write("bad.json", text);
  const auto r = test::run_cli("audit " + q(bad), true);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("bad.json: field 'guards[0].position'") &&
                           Catch::Contains("beyond +-1e15 m"));
  const auto e =
      test::run_cli("export " + q(bad) + " -o " + q(dir.path() / "m") + " --origin 47,8,400", true);
  CHECK(e.exit_code == 1);
  CHECK_THAT(e.output, Catch::Contains("field 'guards[0].position'"));
}

TEST_CASE("export refuses origins, speeds, altitudes and holds beyond their limits",
          "[cli][hardening]") {
  test::TempDir dir;
  const auto plan = dir.write("plan.json", "{}");  // the flags are checked before the plan is read
  const struct {
    const char* flags;
    const char* named;
  } cases[] = {{"--origin 47,8,-1e9", "--origin"},
               {"--origin 47,8,1e30", "--origin"},
               {"--origin 47,8,0 --speed 1e9", "--speed"},
               {"--origin 47,8,0 --speed 0", "--speed"},
               {"--origin 47,8,0 --takeoff-alt 1e9", "--takeoff-alt"},
               {"--origin 47,8,0 --hold 1e9", "--hold"}};
  for (const auto& c : cases) {
    const auto r =
        test::run_cli("export " + q(plan) + " -o " + q(dir.path() / "m") + " " + c.flags, true);
    CAPTURE(c.flags, r.output);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Catch::Contains(std::string("invalid ") + c.named));
  }
}

TEST_CASE("a bad OBJ vertex is named by the file's line and numbering", "[cli][hardening]") {
  test::TempDir dir;
  std::string text = kCube;
  const auto v7 = text.find("v 1 1 1");
  for (const char* value : {"v 1 nan 1", "v 1 1e300 1"}) {
    std::string bad = text;
    bad.replace(v7, 7, value);
    const auto mesh = dir.write("bad.obj", bad);
    const auto views = dir.write("views.csv", "2,0.5,0.5\n");
    const auto r = test::run_cli("audit " + q(mesh) + " --viewpoints " + q(views), true);
    CAPTURE(value, r.output);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output,
               Catch::Contains("bad.obj: line 7: vertex 7") && Catch::Contains("(triangle 2)"));
  }
}

TEST_CASE("a camera file's unknown key and a fractional pixel count are refused by line",
          "[cli][hardening]") {
  test::TempDir dir;
  const auto mesh = dir.write("cube.obj", kCube);
  const std::string good =
      "name = \"test\"\nsensor_width_mm = 13.2\nsensor_height_mm = 8.8\nfocal_length_mm = 8.8\n"
      "image_width_px = 5472\nimage_height_px = 3648\n";
  const struct {
    std::string from, to, message;
  } cases[] = {
      {"focal_length_mm", "focal_lenght_mm",
       "cam.toml: line 4: unknown key 'focal_lenght_mm' (did you mean 'focal_length_mm'?)"},
      {"5472", "5472.5", "cam.toml: line 5: key image_width_px must be an integer (pixels)"}};
  for (const auto& c : cases) {
    std::string text = good;
    text.replace(text.find(c.from), c.from.size(), c.to);
    const auto cam = dir.write("cam.toml", text);
    const auto r = test::run_cli(
        "plan " + q(mesh) + " -o " + q(dir.path() / "p") + " --no-render --camera " + q(cam), true);
    CAPTURE(r.output);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Catch::Contains(c.message));
  }
}

namespace {

test::CliResult run_batch(const test::TempDir& dir, const std::string& inputs,
                          const std::string& flags) {
  return test::run_cli("batch " + inputs + " -o " + q(dir.path() / "out") +
                           " --no-render --quiet --jobs 1 --patch-size 0.5 " + flags,
                       true, 120);
}

}  // namespace

TEST_CASE("a manifest's unknown column and bad cell are refused by file, line and column",
          "[cli][hardening][batch]") {
  test::TempDir dir;
  dir.write("cube.obj", kCube);
  const struct {
    const char* csv;
    const char* message;
  } cases[] = {{"path,max_rnage\ncube.obj,3\n",
                "m.csv: line 2: unknown column 'max_rnage' (did you mean 'max_range'?)"},
               {"path,max_range\ncube.obj,abc\n",
                "m.csv: line 2, column 'max_range': --max-range: must be a number in (0, inf] (got "
                "'abc')"},
               {"path,guards\ncube.obj,greedyy\n", "m.csv: line 2, column 'guards': --guards"}};
  for (const auto& c : cases) {
    const auto m = dir.write("m.csv", c.csv);
    const auto r = run_batch(dir, q(m), "");
    CAPTURE(c.csv, r.output);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Catch::Contains(c.message));
    CHECK_FALSE(std::filesystem::exists(dir.path() / "out" / "cube.obj" / "plan.json"));
  }
}

TEST_CASE("a second batch on a locked output folder refuses, and resume compares values",
          "[cli][hardening][batch]") {
  test::TempDir dir;
  const auto mesh = dir.write("cube.obj", kCube);
  std::filesystem::create_directories(dir.path() / "out");
  {
    // Another batch holds the folder: the lock is taken here, as a running batch takes it.
    const auto lock_file = dir.path() / "out" / ".sightline-batch.lock";
    const int fd = ::open(lock_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    REQUIRE(fd >= 0);
    REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
    const auto r = run_batch(dir, q(mesh), "--max-range 3");
    ::close(fd);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Catch::Contains("the folder is in use by another `sightline batch`"));
    CHECK_FALSE(std::filesystem::exists(dir.path() / "out" / "summary.csv"));
  }
  REQUIRE(run_batch(dir, q(mesh), "--max-range 3").exit_code == 0);
  const auto skipped = [&] {
    std::ifstream in(dir.path() / "out" / "summary.json");
    return nlohmann::json::parse(in)["rows"][0]["skipped"].get<bool>();
  };
  CHECK_FALSE(skipped());
  // The lock of the finished run is gone with its process; 3.0 is the same value as 3.
  REQUIRE(run_batch(dir, q(mesh), "--max-range 3.0").exit_code == 0);
  CHECK(skipped());
  REQUIRE(run_batch(dir, q(mesh), "--max-range 3.5").exit_code == 0);
  CHECK_FALSE(skipped());
}

namespace {

std::vector<std::string> names_in(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("a reused plan folder holds only the new run's files", "[cli][hardening]") {
  test::TempDir dir;
  const auto mesh = dir.write("cube.obj", kCube);
  const auto out = dir.path() / "p";
  std::filesystem::create_directories(out);
  // An earlier run's pictures and missions, and a file that is not Sightline's.
  for (const char* n : {"report.html", "view_iso.png", "mission.plan", "mission.kml",
                        "mission_02.csv", "sorties.json", "notes.txt"}) {
    std::ofstream(out / n) << "old\n";
  }
  const auto r = test::run_cli(
      "plan " + q(mesh) + " -o " + q(out) + " --no-render --max-range 3 --patch-size 0.5", true,
      120);
  CAPTURE(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Catch::Contains("removed stale: ") && Catch::Contains("mission.kml"));
  CHECK(names_in(out) == std::vector<std::string>{"config.toml", "guards.csv", "notes.txt",
                                                  "path.csv", "path.gltf", "path.ply",
                                                  "plan.json"});
  // Nothing of the staging is left beside the folder.
  CHECK(names_in(dir.path()) == std::vector<std::string>{"cube.obj", "p"});
}

TEST_CASE("export with a format that cannot be written leaves the folder as it was",
          "[cli][hardening]") {
  test::TempDir dir;
  const auto mesh = dir.write("cube.obj", kCube);
  const auto plan = dir.path() / "p";
  REQUIRE(test::run_cli("plan " + q(mesh) + " -o " + q(plan) +
                            " --no-render --quiet --max-range 3 --patch-size 0.5 "
                            "--min-altitude 0.1",
                        true, 120)
              .exit_code == 0);
  const auto out = dir.path() / "m";
  const std::string cmd = "export " + q(plan / "plan.json") + " -o " + q(out);
  REQUIRE(test::run_cli(cmd + " --origin 47,8,400", true).exit_code == 0);
  const std::string before = test::read_text(out / "mission.plan");
  REQUIRE(!before.empty());
  // mission.kml becomes a folder: the second export (another origin) fails on it.
  std::filesystem::remove(out / "mission.kml");
  std::filesystem::create_directories(out / "mission.kml");
  const auto r = test::run_cli(cmd + " --origin 46,7,500", true);
  CAPTURE(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("mission.kml: is a folder"));
  CHECK(test::read_text(out / "mission.plan") == before);  // the earlier mission stands, unchanged
  CHECK(names_in(out) == std::vector<std::string>{"mission.csv", "mission.kml", "mission.plan",
                                                  "mission.waypoints"});
  CHECK(names_in(dir.path()) == std::vector<std::string>{"cube.obj", "m", "p"});
}

TEST_CASE("a start inside material names --start, and a 1e-30 scale names --scale",
          "[cli][hardening]") {
  test::TempDir dir;
  const auto mesh = dir.write("cube.obj", kCube);
  const std::string plan = "plan " + q(mesh) + " -o " + q(dir.path() / "p") +
                           " --no-render --max-range 3 --patch-size 0.5 ";
  const auto inside = test::run_cli(plan + "--start 0.5,0.5,0.5", true);
  CHECK(inside.exit_code == 2);
  CHECK_THAT(inside.output, Catch::Contains("invalid --start: the start (0.5, 0.5, 0.5) is "
                                            "inside material"));
  CHECK_FALSE(std::filesystem::exists(dir.path() / "p" / "plan.json"));
  const auto tiny = test::run_cli(plan + "--scale 1e-30", true);
  CHECK(tiny.exit_code == 1);
  CHECK_THAT(tiny.output,
             Catch::Contains("below the smallest size") && Catch::Contains("check --scale"));
}

TEST_CASE("a workspace out of range of the model ends no_free_space with the cause",
          "[cli][hardening]") {
  test::TempDir dir;
  const auto mesh = dir.write("cube.obj", kCube);
  const auto r = test::run_cli("plan " + q(mesh) + " -o " + q(dir.path() / "p") +
                                   " --no-render --max-range 2 --patch-size 0.5 "
                                   "--workspace 10,10,10,11,11,11",
                               true);
  CAPTURE(r.output);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output,
             Catch::Contains("no free space sees the surface") && Catch::Contains("--max-range"));
  std::ifstream in(dir.path() / "p" / "plan.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["status"] == "no_free_space");
  CHECK(j["guards"].empty());
}

TEST_CASE("audit counts identical viewpoints once", "[cli][hardening]") {
  test::TempDir dir;
  const auto mesh = dir.write("cube.obj", kCube);
  const auto once = dir.write("once.csv", "2,0.5,0.5\n0.5,0.5,2\n");
  const auto twice = dir.write("twice.csv", "2,0.5,0.5\n0.5,0.5,2\n2,0.5,0.5\n2.0,0.50,0.5\n");
  const auto json_of = [&](const std::filesystem::path& v) {
    return nlohmann::json::parse(
        test::run_cli("audit " + q(mesh) + " --viewpoints " + q(v) + " --points 2000 --json", false)
            .output);
  };
  const auto a = json_of(once), b = json_of(twice);
  CHECK(b["viewpoints"] == 2);
  CHECK(a["coverage"] == b["coverage"]);  // the same samples and viewpoints: the same answer
  const auto r =
      test::run_cli("audit " + q(mesh) + " --viewpoints " + q(twice) + " --points 200", true);
  CHECK_THAT(r.output,
             Catch::Contains("2 duplicate viewpoints (same position and view) audited once"));
}

TEST_CASE("a killed run's staging folder is removed by the next plan, a live run's is left",
          "[cli][hardening]") {
  test::TempDir dir;
  const auto mesh = dir.write("cube.obj", kCube);
  // A run killed by SIGKILL while writing: it held the lock on its staging folder, as every
  // writer does (io/staged_folder.hpp), and could not remove the folder.
  const auto dead = dir.path() / ".p.staging-dead01";
  std::filesystem::create_directories(dead);
  std::ofstream(dead / "guards.csv") << "half written\n";
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    const int fd = ::open(dead.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd >= 0 && ::flock(fd, LOCK_EX) == 0) ::raise(SIGKILL);
    ::_exit(1);
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(WIFSIGNALED(status));
  // A run still writing: this test process holds its lock.
  const auto live = dir.path() / ".p.staging-live01";
  std::filesystem::create_directories(live);
  std::ofstream(live / "guards.csv") << "being written\n";
  const int fd = ::open(live.c_str(), O_RDONLY | O_DIRECTORY);
  REQUIRE(fd >= 0);
  REQUIRE(::flock(fd, LOCK_EX) == 0);

  const auto r = test::run_cli("plan " + q(mesh) + " -o " + q(dir.path() / "p") +
                                   " --no-render --max-range 3 --patch-size 0.5 --quiet",
                               true, 120);
  ::close(fd);
  CAPTURE(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Catch::Contains("removed stale: ") && Catch::Contains(".p.staging-dead01"));
  CHECK_FALSE(std::filesystem::exists(dead));
  CHECK(std::filesystem::exists(live / "guards.csv"));
  CHECK(names_in(dir.path()) == std::vector<std::string>{".p.staging-live01", "cube.obj", "p"});
}

namespace {

// Runs `sightline ARGS` with a terminal as its stdout and stderr (util-linux `script`), as a
// user at a shell sees it; returns what the terminal showed.
std::string run_on_terminal(const std::string& args) {
  const std::string inner = test::shell_quote(SIGHTLINE_CLI) + " " + args;
  const std::string cmd = "timeout 60 script -qec " + test::shell_quote(inner) + " /dev/null";
  std::string out;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return out;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  ::pclose(pipe);
  return out;
}

}  // namespace

TEST_CASE("audit shows its progress on a terminal, and --quiet none", "[cli][hardening]") {
  if (std::system("command -v script >/dev/null 2>&1") != 0) {
    WARN("util-linux script not found: no terminal to test the progress line on");
    return;
  }
  test::TempDir dir;
  const auto mesh = dir.write("cube.obj", kCube);
  // 1,600 distinct viewpoints on a shell around the cube.
  std::string csv = "x,y,z\n";
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      const double a = 6.283185307 * i / 40, b = 3.14159265 * (j + 0.5) / 40;
      csv += std::to_string(0.5 + 3 * std::cos(a) * std::sin(b)) + "," +
             std::to_string(0.5 + 3 * std::sin(a) * std::sin(b)) + "," +
             std::to_string(0.5 + 3 * std::cos(b)) + "\n";
    }
  const auto views = dir.write("views.csv", csv);
  const std::string audit = "audit " + q(mesh) + " --viewpoints " + q(views) + " --points 2000";
  const std::string shown = run_on_terminal(audit);
  CAPTURE(shown);
  CHECK_THAT(shown, Catch::Contains("visibility: 0 of 2000 samples (1600 viewpoints)") &&
                        Catch::Contains("visibility: 2000 of 2000 samples (1600 viewpoints)") &&
                        Catch::Contains("coverability: 2000 of 2000 samples"));
  CHECK_THAT(shown, Catch::Contains("coverage:"));
  const std::string quiet = run_on_terminal(audit + " --quiet");
  CAPTURE(quiet);
  CHECK_THAT(quiet, Catch::Contains("coverage:"));
  CHECK_THAT(quiet, !Catch::Contains("samples ("));
  // Not a terminal (a log, a pipe): a short audit prints no progress line.
  const auto piped = test::run_cli(audit, true);
  CHECK(piped.exit_code == 0);
  CHECK_THAT(piped.output, !Catch::Contains("progress:"));
}
