// Regression inputs from fuzzing (tests/data/crashers/): each must load and plan, or be refused
// with InputError — the fuzz target's contract, replayed on every test run (and under ASan).
#include <catch2/catch.hpp>
#include <filesystem>
#include <vector>

#include "core/error.hpp"
#include "core/planner.hpp"
#include "fuzz/tiny_plan.hpp"
#include "io/mesh_loader.hpp"
#include "tests/temp_dir.hpp"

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

// The fuzzing finds of the binary / container formats (docs/hardening.md): assimp 5.2 crashes on
// each of them, so the precheck must refuse them with a reason, not let them through.
TEST_CASE("binary-format crashers are refused with the reason", "[io][fuzz]") {
  const fs::path dir = fs::path(SIGHTLINE_SOURCE_DIR) / "tests/data/crashers";
  const std::vector<std::pair<std::string, std::string>> cases = {
      // glTF 2.0 skin used by a node, without inverseBindMatrices: null dereference in assimp.
      {"gltf_skin_without_inverse_bind_matrices.gltf", "skin 0 has no inverseBindMatrices"},
      // The same with a non-UTF-8 byte in the key (assimp's JSON reader takes it).
      {"gltf_skin_key_not_utf8.gltf", "skin 0 has no inverseBindMatrices"},
      // COLLADA <p> list with a non-numeric byte: assimp loops forever, growing memory.
      {"dae_p_list_not_a_number.dae", "<p> holds a character that is not part of a number"},
      // 3MF (zip) whose model part's CRC-32 is wrong in both headers: assimp ai_asserts in
      // ZipArchiveIOSystem.cpp (abort). More zip cases: tests/unit/test_zip_precheck.cpp.
      {"3mf_entry_crc_mismatch.3mf", "zip entry '3D/3dmodel.model': CRC-32 mismatch"},
      // 3MF whose _rels/.rels names a part the package lacks: ai_assert in D3MFOpcPackage.cpp.
      {"3mf_root_part_missing.3mf",
       "root model part '/3D/missing.model' named by '_rels/.rels' "
       "is not in the package"},
      // ASCII FBX whose embedded texture holds a non-base64 character: assimp frees the decoded
      // buffer twice (abort). More FBX cases below.
      {"fbx_content_not_base64.fbx",
       "line 10: the embedded content (Content) is not valid base64: "
       "character 4 ('&', byte 38) is not a base64 character"},
  };
  for (const auto& [file, reason] : cases) {
    INFO(file);
    try {
      (void)io::load_mesh(dir / file, io::LoadOptions{});
      FAIL("loaded");
    } catch (const InputError& e) {
      CHECK(e.reason().find(reason) != std::string::npos);
    }
  }
}

namespace {

// A GLB container: 12-byte header (magic, version 2, total length), then one JSON chunk.
// `declared_total` / `declared_json` override the true lengths (0 = true value).
std::string glb(const std::string& json, std::uint32_t declared_total = 0,
                std::uint32_t declared_json = 0) {
  std::string padded = json;
  while (padded.size() % 4 != 0) padded += ' ';
  auto u32 = [](std::uint32_t v) {
    std::string b(4, '\0');
    for (int i = 0; i < 4; ++i) b[static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xFF);
    return b;
  };
  const auto total = static_cast<std::uint32_t>(20 + padded.size());
  return "glTF" + u32(2) + u32(declared_total ? declared_total : total) +
         u32(declared_json ? declared_json : static_cast<std::uint32_t>(padded.size())) + "JSON" +
         padded;
}

std::string refusal(const fs::path& file) {
  try {
    (void)io::load_mesh(file, io::LoadOptions{});
  } catch (const InputError& e) {
    return e.reason();
  }
  return "(loaded)";
}

}  // namespace

TEST_CASE("glTF and GLB precheck: header lengths, nesting, skins", "[io][fuzz]") {
  test::TempDir t;
  const std::string skinned =
      R"({"asset":{"version":"2.0"},"nodes":[{"skin":0}],"skins":[{"joints":[0]}]})";
  // The JSON chunk of a GLB is checked like a .gltf file.
  CHECK(refusal(t.write("skin.glb", glb(skinned))).find("skin 0 has no inverseBindMatrices") !=
        std::string::npos);
  CHECK(refusal(t.write("skin.gltf", skinned)).find("skin 0 has no inverseBindMatrices") !=
        std::string::npos);
  // An unused skin, or one with its matrices, is not refused by the precheck (whatever assimp
  // then says about this tiny file, it is not the skin message).
  const std::string unused = R"({"asset":{"version":"2.0"},"nodes":[{}],"skins":[{"joints":[0]}]})";
  CHECK(refusal(t.write("unused.gltf", unused)).find("inverseBindMatrices") == std::string::npos);
  // Lengths that do not fit the file.
  CHECK(refusal(t.write("long.glb", glb(unused, 1000000))).find("truncated") != std::string::npos);
  CHECK(refusal(t.write("chunk.glb", glb(unused, 0, 4096))).find("JSON chunk declares 4096") !=
        std::string::npos);
  // 65 levels of nesting are refused, 64 are not (by the precheck).
  auto nested = [](int levels) { return std::string(levels, '[') + std::string(levels, ']'); };
  CHECK(refusal(t.write("deep.gltf", nested(65))).find("nests 65 levels") != std::string::npos);
  CHECK(refusal(t.write("ok.gltf", nested(64))).find("nests") == std::string::npos);
}

TEST_CASE("COLLADA precheck: integer lists hold only numbers", "[io][fuzz]") {
  test::TempDir t;
  auto dae = [](const std::string& p) {
    return "<?xml version=\"1.0\"?>\n<COLLADA version=\"1.4.1\">\n<param name=\"X\"/>\n"
           "<triangles count=\"1\">\n<p>" + p + "</p>\n</triangles>\n</COLLADA>\n";
  };
  CHECK(refusal(t.write("bad.dae", dae("0 1 x 2"))) ==
        "line 5: <p> holds a character that is not part of a number (byte 120)");
  // Numbers, signs and white space pass the precheck (assimp then judges the tiny file).
  CHECK(refusal(t.write("good.dae", dae("0 1\n-2\t+3"))).find("holds a character") ==
        std::string::npos);
}

TEST_CASE("FBX precheck: embedded content must be base64", "[io][fuzz]") {
  test::TempDir t;
  // A Video connected to a texture, as in the minimised crasher: assimp decodes its Content.
  auto fbx = [](const std::string& content) {
    return "; FBX 7.5.0 project file\nObjects:  {\n\tVideo: 2, \"Video::v\", \"Clip\" {\n"
           "\t\tContent: , " + content + "\n\t}\n\tTexture: 3, \"Texture::t\", \"\" {\n\t}\n}\n"
           "Connections:  {\n\tC: \"OO\",2,3\n}\n";
  };
  const std::string defect = "line 4: the embedded content (Content) ";
  // Each of these makes assimp 5.2's decoder yield a size other than the one it allocated
  // (checked against raw assimp: double free), or read a token of length -2.
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"\"AAA\xb6\"", "character 4 (byte 182) is not a base64 character"},
      {"\"AA=A\"", "character 3 ('=', byte 61) is not a base64 character"},
      {"\"AAAAAAAA=\"", "it has '=' padding but 9 characters, not a multiple of 4"},
      {"\"AAAAAAAA==\"", "it has '=' padding but 10 characters, not a multiple of 4"},
      {"\"AAAAA\"", "its length, 5 characters, is one more than a multiple of 4"},
      // Every token is decoded on its own, the second one too.
      {"\"AAAA\",\"AAA&\"", "character 4 ('&', byte 38) is not a base64 character"},
      {"\"AAAA\", 1", "holds a token that is not a quoted string"},
  };
  for (const auto& [content, reason] : refused) {
    INFO(content);
    CHECK(refusal(t.write("bad.fbx", fbx(content))) ==
          defect + (reason.rfind("holds", 0) == 0 ? reason : "is not valid base64: " + reason));
  }
  // Standard and unpadded base64, and an empty token, pass the precheck (assimp then finds no
  // mesh in this file, which is a different refusal).
  for (const std::string content : {"\"AAAA\"", "\"AAAAAA==\"", "\"AAAAAAA=\"", "\"AAAAAA\"", "\"\"",
                                    "\"AAAA\";\"AAA&\" (a comment)"}) {
    INFO(content);
    CHECK(refusal(t.write("good.fbx", fbx(content))).find("embedded content") == std::string::npos);
  }
  // Names: an unclaimed extension reaches FBX's signature check ("FBX" in the head), so it is
  // checked; an .obj name is read by the OBJ importer only, so the FBX check does not apply.
  CHECK(refusal(t.write("model.bin", fbx("\"AAA&\""))).find("embedded content") != std::string::npos);
  CHECK(refusal(t.write("model.obj", fbx("\"AAA&\""))).find("embedded content") == std::string::npos);
}
