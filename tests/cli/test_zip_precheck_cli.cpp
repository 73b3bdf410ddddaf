// The zip / 3MF precheck through the CLI: a package with a corrupt entry makes `sightline info`
// exit 1 with a message naming the file and the entry (the precheck itself:
// unit/test_zip_precheck).
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "fuzz/zip_writer.hpp"
#include "tests/cli_run.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;
namespace fs = std::filesystem;

TEST_CASE("the CLI refuses a corrupt 3MF with exit 1, naming the file", "[io][zip][cli]") {
  test::TempDir t;
  // The CRC is checked on the stored bytes, before any XML is read: any model text will do.
  auto bad_crc = fuzz::package_3mf_entries("<model/>");
  bad_crc[2].crc_xor = 1;
  const fs::path file = t.write("crc.3mf", fuzz::zip(bad_crc));
  const auto r = test::run_cli("info " + test::shell_quote(file.string()), true);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains(
                           file.string() + ": zip entry '3D/3dmodel.model': CRC-32 mismatch"));
}
