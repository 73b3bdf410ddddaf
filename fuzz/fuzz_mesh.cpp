// libFuzzer target: arbitrary bytes as a mesh file, then the whole pipeline on a tiny budget.
// The bytes are written to a temporary file whose extension is fixed at compile time
// (SIGHTLINE_FUZZ_EXT), so each format's importer and pre-checks are fuzzed by their own
// binary with their own corpus; going through a real file exercises exactly what the CLI does.
//
// Contract checked: loading either succeeds or throws sightline::Error (InputError for bad
// files); a loaded mesh always plans without throwing. Anything else — a crash, an ASan/UBSan
// report, another exception type escaping — is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/error.hpp"
#include "core/planner.hpp"
#include "fuzz/tiny_plan.hpp"
#include "io/mesh_loader.hpp"

namespace {

// One temp file per process, reused for every input: libFuzzer runs inputs back to back.
const std::string& temp_path() {
  static const std::string path = [] {
    std::string tmpl =
        (std::filesystem::temp_directory_path() / "sightline-fuzz-XXXXXX" SIGHTLINE_FUZZ_EXT)
            .string();
    const int fd = ::mkstemps(tmpl.data(), static_cast<int>(sizeof(SIGHTLINE_FUZZ_EXT) - 1));
    if (fd < 0) std::abort();  // cannot fuzz at all without a scratch file
    ::close(fd);
    return tmpl;
  }();
  return path;
}

void write_all(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = temp_path();
  write_all(path, data, size);

  sightline::io::LoadOptions load;
  // Small models only: the fuzzer looks for bugs, not for slow inputs.
  load.max_triangles = 5000;
  sightline::io::LoadedMesh loaded;
  try {
    loaded = sightline::io::load_mesh(path, load);
  } catch (const sightline::Error&) {
    return 0;  // a clean rejection is the expected outcome for most inputs
  }

  const sightline::PlanOptions o = sightline::fuzz::tiny_plan_options(loaded.mesh);
  // Any exception here escapes and is reported: a mesh the loader accepted must be plannable.
  (void)sightline::plan_inspection(loaded.mesh, o);
  return 0;
}
