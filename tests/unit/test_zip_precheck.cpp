// The zip / 3MF precheck (io/zip_precheck.*): packages built here byte by byte, each with one
// defect assimp 5.2 aborts on (ai_assert: wrong CRC, missing root model part) or another that
// must be refused with its reason; the intact package loads with its known triangle count.
#include <catch2/catch.hpp>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "fuzz/zip_writer.hpp"
#include "io/mesh_loader.hpp"
#include "io/zip_precheck.hpp"
#include "tests/temp_dir.hpp"

using namespace sightline;
using fuzz::reference_crc32;
using fuzz::rels;
using fuzz::zip;
using fuzz::ZipEntry;
namespace fs = std::filesystem;

namespace {

// A unit tetrahedron: 4 vertices, 4 triangles.
const std::string kModel =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<model unit=\"millimeter\" "
    "xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\"><resources><object "
    "id=\"1\" type=\"model\"><mesh><vertices><vertex x=\"0\" y=\"0\" z=\"0\"/><vertex x=\"1\" "
    "y=\"0\" z=\"0\"/><vertex x=\"0\" y=\"1\" z=\"0\"/><vertex x=\"0\" y=\"0\" z=\"1\"/>"
    "</vertices><triangles><triangle v1=\"0\" v2=\"2\" v3=\"1\"/><triangle v1=\"0\" v2=\"1\" "
    "v3=\"3\"/><triangle v1=\"0\" v2=\"3\" v3=\"2\"/><triangle v1=\"1\" v2=\"2\" v3=\"3\"/>"
    "</triangles></mesh></object></resources><build><item objectid=\"1\"/></build></model>\n";

std::vector<ZipEntry> package() { return fuzz::package_3mf_entries(kModel); }

std::string zip_refusal(const fs::path& file) {
  try {
    (void)io::load_mesh(file, io::LoadOptions{});
  } catch (const InputError& e) {
    CHECK(e.file() == file.string());
    return e.reason();
  }
  return "(loaded)";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("an intact 3MF package passes the zip precheck and loads", "[io][zip]") {
  CHECK(reference_crc32("123456789") == 0xCBF43926u);  // the CRC-32 check value
  test::TempDir t;
  const auto mesh = io::load_mesh(t.write("tet.3mf", zip(package())), io::LoadOptions{}).mesh;
  CHECK(mesh.triangle_count() == 4);
  // Entry names as assimp simplifies them ("./" prefix, backslashes) still find the root part.
  auto odd = package();
  odd[2].name = "./3D\\3dmodel.model";
  CHECK(io::load_mesh(t.write("odd.3mf", zip(odd)), io::LoadOptions{}).mesh.triangle_count() == 4);
}

TEST_CASE("zip entries with a wrong CRC, size or method are refused", "[io][zip]") {
  test::TempDir t;
  auto bad_crc = package();
  bad_crc[2].crc_xor = 1;  // assimp: ai_assert in ZipArchiveIOSystem.cpp, abort
  auto hex = [](std::uint32_t v) {
    char b[16];
    std::snprintf(b, sizeof b, "0x%08x", v);
    return std::string(b);
  };
  const std::uint32_t data_crc = reference_crc32(kModel);
  CHECK(zip_refusal(t.write("crc.3mf", zip(bad_crc))) ==
        "zip entry '3D/3dmodel.model': CRC-32 mismatch (stored " + hex(data_crc ^ 1u) + ", data " +
            hex(data_crc) + ")");
  // A wrong CRC in an entry assimp's 3MF reader never opens is still a corrupt file.
  auto bad_types = package();
  bad_types[0].crc_xor = 0x80000000u;
  CHECK(contains(zip_refusal(t.write("types.3mf", zip(bad_types))),
                 "zip entry '[Content_Types].xml': CRC-32 mismatch"));

  auto local = package();
  local[2].local_crc_xor = 1;  // local header disagrees with the central directory
  CHECK(contains(zip_refusal(t.write("local.3mf", zip(local))),
                 "zip entry '3D/3dmodel.model' cannot be opened"));

  auto longer = package();
  longer[2].extra_size = 1000;  // assimp would allocate the declared size, then fail
  CHECK(zip_refusal(t.write("size.3mf", zip(longer))) ==
        "zip entry '3D/3dmodel.model' inflates to " + std::to_string(kModel.size()) +
            " bytes, its directory entry says " + std::to_string(kModel.size() + 1000));

  auto method = package();
  method[2].method = 99;  // no such compression method
  CHECK(contains(zip_refusal(t.write("method.3mf", zip(method))),
                 "zip entry '3D/3dmodel.model' cannot be opened (compression method 99"));

  auto dots = package();
  dots.push_back({"3D/../../evil.model", "x"});
  CHECK(contains(zip_refusal(t.write("dots.3mf", zip(dots))), "has a '..' folder in its name"));
}

TEST_CASE("a 3MF package must name an existing root model part", "[io][zip]") {
  test::TempDir t;
  auto missing = package();
  missing[1].data = rels("/3D/missing.model");  // assimp: ai_assert in D3MFOpcPackage.cpp, abort
  CHECK(zip_refusal(t.write("missing.3mf", zip(missing))) ==
        "the 3MF root model part '/3D/missing.model' named by '_rels/.rels' is not in the "
        "package (or is empty)");
  auto empty = package();
  empty[2].data.clear();  // assimp lists only non-empty entries
  CHECK(contains(zip_refusal(t.write("empty.3mf", zip(empty))), "is not in the package"));

  auto not_xml = package();
  not_xml[1].data = "<Relationships><Relationship";  // assimp then opens "" and aborts
  CHECK(zip_refusal(t.write("notxml.3mf", zip(not_xml))) ==
        "zip entry '_rels/.rels' (the 3MF package relationships) is not well-formed XML");

  auto no_rels = package();
  no_rels.erase(no_rels.begin() + 1);
  CHECK(contains(zip_refusal(t.write("norels.3mf", zip(no_rels))),
                 "3MF package without '_rels/.rels'"));

  auto other_type = package();
  other_type[1].data = rels("/3D/3dmodel.model", "http://example.com/thumbnail");
  CHECK(contains(zip_refusal(t.write("type.3mf", zip(other_type))),
                 "'_rels/.rels' has no 3MF start-part relationship"));

  CHECK(zip_refusal(t.write("text.3mf", "solid x\nendsolid x\n")) ==
        "not a zip archive (a 3MF file is a zip package), or its end of central directory record "
        "is corrupt");
}

TEST_CASE("zips reach the precheck whenever a zip-reading importer may open them", "[io][zip]") {
  io::ZipCheck c;
  CHECK(io::zip_check_for("a.3mf", c));
  CHECK((c.zip_expected && c.package_3mf));
  CHECK(io::zip_check_for("a.DAE", c));  // COLLADA reads zipped .dae / .zae too
  CHECK_FALSE((c.zip_expected || c.package_3mf));
  CHECK(io::zip_check_for("a.unknown-extension", c));  // every importer's CanRead is tried
  CHECK_FALSE(io::zip_check_for("a.obj", c));           // only the OBJ reader sees it
  CHECK_FALSE(io::zip_check_for("a.stl", c));

  // A zip under an unknown name reaches assimp's 3MF CanRead, which opens the root part:
  // refused for the same reason as a .3mf.
  test::TempDir t;
  auto missing = package();
  missing[1].data = rels("/3D/missing.model");
  CHECK(contains(zip_refusal(t.write("model.bin", zip(missing))), "is not in the package"));
}
