// libFuzzer target: arbitrary bytes as a mesh file, then the whole pipeline on a tiny budget.
// The bytes are written to a temporary file whose extension is fixed at compile time
// (SIGHTLINE_FUZZ_EXT), so each format's importer and pre-checks are fuzzed by their own
// binary with their own corpus; going through a real file exercises exactly what the CLI does.
//
// fuzz_mesh_3mfmodel (SIGHTLINE_FUZZ_3MF_MODEL) takes the bytes as the root model part's XML
// and wraps them in an intact 3MF package (fuzz/zip_writer.hpp), so mutations reach assimp's
// 3MF XML reader instead of failing the zip's CRC check.
//
// Contract checked: loading either succeeds or throws sightline::Error (InputError for bad
// files); a loaded mesh always plans without throwing. Anything else — a crash, an ASan/UBSan
// report, another exception type escaping — is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "core/planner.hpp"
#include "fuzz/scratch_file.hpp"
#include "fuzz/tiny_plan.hpp"
#include "fuzz/zip_writer.hpp"
#include "io/mesh_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  sightline::io::LoadOptions load;
  // Small models only: the fuzzer looks for bugs, not for slow inputs.
  load.max_triangles = 5000;
  sightline::io::LoadedMesh loaded;
  try {
#ifdef SIGHTLINE_FUZZ_3MF_MODEL
    const std::string model(reinterpret_cast<const char*>(data), size);
    const std::string package = sightline::fuzz::zip(sightline::fuzz::package_3mf_entries(model));
    const sightline::fuzz::ScratchFile file(reinterpret_cast<const std::uint8_t*>(package.data()),
                                            package.size(), SIGHTLINE_FUZZ_EXT);
#else
    const sightline::fuzz::ScratchFile file(data, size, SIGHTLINE_FUZZ_EXT);
#endif
    loaded = sightline::io::load_mesh(file.path(), load);
  } catch (const sightline::Error&) {
    return 0;  // a clean rejection is the expected outcome for most inputs
  }

  const sightline::PlanOptions o = sightline::fuzz::tiny_plan_options(loaded.mesh);
  // Any exception here escapes and is reported: a mesh the loader accepted must be plannable.
  (void)sightline::plan_inspection(loaded.mesh, o);
  return 0;
}
