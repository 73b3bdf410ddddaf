// Seeds for the 3MF fuzz targets: fuzz_seeds_3mf OUT_3MF OUT_MODEL FILE...
// Each FILE is a .3mf package (copied) or a model of another format, imported by assimp and
// exported with assimp's 3MF exporter. Every package goes to OUT_3MF/seed-N.3mf (for
// fuzz_mesh_3mf) and its root model part's XML to OUT_MODEL/seed-N.model (for
// fuzz_mesh_3mfmodel). Files assimp cannot import or export are skipped with a message.
// Prints the number of seeds written; exits 1 if none.
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <minizip/unzip.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

namespace fs = std::filesystem;

namespace {

// The first entry whose name ends in ".model" (the exporter writes "3D/3DModel.model", the
// test models "3D/3dmodel.model"); empty if the package has none.
std::string model_part(const fs::path& package) {
  unzFile zip = unzOpen64(package.c_str());
  if (zip == nullptr) return {};
  std::string out;
  for (int step = unzGoToFirstFile(zip); step == UNZ_OK && out.empty();
       step = unzGoToNextFile(zip)) {
    char name[512];
    unz_file_info info;
    if (unzGetCurrentFileInfo(zip, &info, name, sizeof name, nullptr, 0, nullptr, 0) != UNZ_OK) {
      break;
    }
    const std::string n(name);
    if (n.size() < 6 || n.compare(n.size() - 6, 6, ".model") != 0) continue;
    if (unzOpenCurrentFile(zip) != UNZ_OK) break;
    char buf[65536];
    int got = 0;
    while ((got = unzReadCurrentFile(zip, buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(got));
    unzCloseCurrentFile(zip);
  }
  unzClose(zip);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: fuzz_seeds_3mf OUT_3MF OUT_MODEL FILE...\n";
    return 2;
  }
  const fs::path out_3mf = argv[1];
  const fs::path out_model = argv[2];
  fs::create_directories(out_3mf);
  fs::create_directories(out_model);
  int written = 0;
  for (int i = 3; i < argc; ++i) {
    const fs::path in = argv[i];
    const fs::path package = out_3mf / ("seed-" + std::to_string(written) + ".3mf");
    std::string ext = in.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".3mf") {
      fs::copy_file(in, package, fs::copy_options::overwrite_existing);
    } else {
      Assimp::Importer importer;
      const aiScene* scene = importer.ReadFile(in.string(), aiProcess_Triangulate);
      if (scene == nullptr || scene->mNumMeshes == 0) {
        std::cerr << "fuzz_seeds_3mf: skipped " << in << ": " << importer.GetErrorString() << "\n";
        continue;
      }
      Assimp::Exporter exporter;
      if (exporter.Export(scene, "3mf", package.string()) != AI_SUCCESS) {
        std::cerr << "fuzz_seeds_3mf: skipped " << in << ": " << exporter.GetErrorString() << "\n";
        continue;
      }
    }
    const std::string model = model_part(package);
    if (model.empty()) {
      std::cerr << "fuzz_seeds_3mf: skipped " << in << ": no model part\n";
      fs::remove(package);
      continue;
    }
    std::ofstream(out_model / ("seed-" + std::to_string(written) + ".model"), std::ios::binary)
        << model;
    ++written;
  }
  std::cout << written << "\n";
  return written > 0 ? 0 : 1;
}
