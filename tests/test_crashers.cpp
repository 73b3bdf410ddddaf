// Regression inputs from fuzzing (tests/data/crashers/): each must load and plan, or be refused
// with InputError — the fuzz target's contract, replayed on every test run (and under ASan).
#include <catch2/catch.hpp>
#include <filesystem>
#include <vector>

#include "core/error.hpp"
#include "core/planner.hpp"
#include "fuzz/tiny_plan.hpp"
#include "io/mesh_loader.hpp"

using namespace sightline;
namespace fs = std::filesystem;

TEST_CASE("every fuzzing crasher loads and plans, or is an InputError", "[io][fuzz]") {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(SIGHTLINE_SOURCE_DIR) / "tests/data/crashers")) {
    if (e.is_regular_file() && e.path().extension() != ".md") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    INFO(f.string());
    io::LoadOptions load;
    load.max_triangles = 5000;  // as in fuzz/fuzz_mesh.cpp
    io::LoadedMesh loaded;
    try {
      loaded = io::load_mesh(f, load);
    } catch (const InputError& e) {
      CHECK_FALSE(e.reason().empty());
      continue;
    }
    const PlanOptions o = fuzz::tiny_plan_options(loaded.mesh);  // as the fuzzer plans
    CHECK_NOTHROW(plan_inspection(loaded.mesh, o));
  }
}
