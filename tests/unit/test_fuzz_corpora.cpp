// The seed corpora of the input-file fuzz targets (tests/fuzz_corpus/KIND, fuzz/fuzz_input.cpp),
// replayed through the same reads on every test run: each file is read or refused with a typed
// error (sightline::Error naming the file), never anything else. Each kind's corpus keeps at
// least one file that is read and one that is refused, so the seeds reach both outcomes.
#include <algorithm>
#include <catch2/catch.hpp>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "fuzz/input_readers.hpp"

using namespace sightline;
namespace fs = std::filesystem;

TEST_CASE("every input-file fuzz seed is read or refused with a typed error", "[io][fuzz]") {
  for (const auto& kind : fuzz::kInputKinds) {
    const fs::path dir = fs::path(SIGHTLINE_SOURCE_DIR) / "tests/fuzz_corpus" / kind.name;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    std::size_t read = 0, refused = 0;
    for (const auto& f : files) {
      INFO(f.string());
      try {
        kind.read(f.string());
        ++read;
      } catch (const Error& e) {
        // The message names the file it refuses.
        CHECK_THAT(e.what(), Catch::Contains(f.filename().string()));
        ++refused;
      } catch (const std::exception& e) {
        FAIL("untyped exception: " << e.what());
      }
    }
    INFO(kind.name);
    CHECK(read >= 1);
    CHECK(refused >= 1);
  }
}
