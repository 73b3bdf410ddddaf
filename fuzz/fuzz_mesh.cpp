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
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/error.hpp"
#include "core/planner.hpp"
#include "fuzz/tiny_plan.hpp"
#include "fuzz/zip_writer.hpp"
#include "io/mesh_loader.hpp"

namespace {

// One scratch file per input, removed as soon as the input is loaded: the loaders need the
// file only while load_mesh runs, and with -fork=1 every job is a new process, so a file kept
// per process was left behind by each. A process that dies inside the load (a finding) cannot
// remove its file: scripts/fuzz.sh points TMPDIR at a folder of its own and removes it.
class ScratchFile {
 public:
  ScratchFile(const std::uint8_t* data, std::size_t size) {
    std::string tmpl =
        (std::filesystem::temp_directory_path() / "sightline-fuzz-XXXXXX" SIGHTLINE_FUZZ_EXT)
            .string();
    const int fd = ::mkstemps(tmpl.data(), static_cast<int>(sizeof(SIGHTLINE_FUZZ_EXT) - 1));
    if (fd < 0) std::abort();  // cannot fuzz at all without a scratch file
    path_ = tmpl;
    for (std::size_t done = 0; done < size;) {
      const ssize_t n = ::write(fd, data + done, size - done);
      if (n <= 0) std::abort();
      done += static_cast<std::size_t>(n);
    }
    ::close(fd);
  }
  ~ScratchFile() { ::unlink(path_.c_str()); }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  sightline::io::LoadOptions load;
  // Small models only: the fuzzer looks for bugs, not for slow inputs.
  load.max_triangles = 5000;
  sightline::io::LoadedMesh loaded;
  try {
#ifdef SIGHTLINE_FUZZ_3MF_MODEL
    const std::string model(reinterpret_cast<const char*>(data), size);
    const std::string package = sightline::fuzz::zip(sightline::fuzz::package_3mf_entries(model));
    const ScratchFile file(reinterpret_cast<const std::uint8_t*>(package.data()), package.size());
#else
    const ScratchFile file(data, size);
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
