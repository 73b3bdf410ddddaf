// libFuzzer target for Sightline's own input files, one binary per kind (SIGHTLINE_FUZZ_KIND:
// plan_json, viewpoints, camera, manifest; see fuzz/input_readers.hpp for what each reads).
// The bytes are written to a scratch file with the kind's extension and read as the commands
// read it.
//
// Contract checked: the read returns or throws sightline::Error (a typed rejection naming the
// file). Anything else — a crash, an ASan/UBSan report, std::bad_alloc from a giant allocation
// (libFuzzer's -malloc_limit_mb turns one into a report first), another exception type
// escaping — is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "fuzz/input_readers.hpp"
#include "fuzz/scratch_file.hpp"

namespace {

const sightline::fuzz::InputKind& kind() {
  for (const auto& k : sightline::fuzz::kInputKinds)
    if (k.name == std::string_view(SIGHTLINE_FUZZ_KIND)) return k;
  std::abort();  // a build mistake: CMake names only the kinds above
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const sightline::fuzz::InputKind& k = kind();
  const sightline::fuzz::ScratchFile file(data, size, std::string(k.extension));
  try {
    k.read(file.path());
  } catch (const sightline::Error&) {
    return 0;  // a clean rejection is the expected outcome for most inputs
  }
  return 0;
}
