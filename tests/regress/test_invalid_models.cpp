// assimp's own collection of broken files: each must fail cleanly (message, exit 1), never crash,
// abort, hang or eat all memory.
#include <catch2/catch.hpp>
#include <filesystem>
#include <vector>

#include "core/error.hpp"
#include "io/mesh_loader.hpp"
#include "tests/cli_run.hpp"

using namespace sightline;
namespace fs = std::filesystem;

namespace {

// Debian's assimp-testmodels package; absent on machines without it.
const fs::path kInvalidDir = "/usr/share/assimp/models/invalid";

std::vector<fs::path> invalid_models() {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(kInvalidDir, ec)) {
    if (e.is_regular_file() && e.path().extension() != ".txt") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST_CASE("every invalid model makes `sightline info` exit 1 with a message", "[io][cli]") {
  const auto files = invalid_models();
  if (files.empty()) {
    WARN(kInvalidDir.string() << " not found (install assimp-testmodels); skipped");
    return;
  }
  for (const auto& f : files) {
    INFO(f.string());
    const auto r = test::run_cli("info " + test::shell_quote(f.string()), true, 60);
    CHECK(r.exit_code == 1);  // 124 = hang, 134 = abort, 139 = crash
    CHECK(r.output.find("error:") != std::string::npos);
  }
}

TEST_CASE("every invalid model makes load_mesh throw InputError", "[io]") {
  const auto files = invalid_models();
  if (files.empty()) {
    WARN(kInvalidDir.string() << " not found (install assimp-testmodels); skipped");
    return;
  }
  for (const auto& f : files) {
    INFO(f.string());
    try {
      io::load_mesh(f);
      FAIL("loaded without error");
    } catch (const InputError& e) {
      CHECK(e.file() == f.string());
      CHECK_FALSE(e.reason().empty());
    }
  }
}
