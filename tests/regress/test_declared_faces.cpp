// Real files of assimp-testmodels against the counts their headers declare
// (io/face_account.hpp).
#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.hpp"
#include "io/face_account.hpp"
#include "io/mesh_loader.hpp"

using namespace sightline;
namespace fs = std::filesystem;

// The real PLY and OFF files of assimp-testmodels: every one that loads delivers exactly the
// triangles its face lists declare (n-2 per n-gon), with no face-loss warning.
TEST_CASE("real PLY and OFF files load the triangles they declare", "[io][ply][real]") {
  const fs::path root = "/usr/share/assimp/models";
  if (!fs::exists(root)) {
    WARN("assimp-testmodels is not installed");
    return;
  }
  std::size_t checked = 0;
  for (const char* sub : {"PLY", "OFF"}) {
    for (const auto& e : fs::directory_iterator(root / sub)) {
      if (!e.is_regular_file()) continue;
      INFO(e.path().string());
      io::LoadedMesh m;
      try {
        m = io::load_mesh(e.path());
      } catch (const InputError&) {
        continue;  // point clouds and invalid files
      }
      INFO(m.faces.triangle_rule);
      REQUIRE(m.faces.declared_triangles.has_value());
      CHECK(*m.faces.declared_triangles == m.faces.loaded_triangles);
      CHECK(io::face_loss_warnings(m.faces).empty());
      ++checked;
    }
  }
  CHECK(checked >= 8);  // 14 files; points.ply, issue623.ply, pond.0.ply, invalid.off are refused
}
