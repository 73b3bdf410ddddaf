#pragma once
// Which file names hold models the loaders read, for picking mesh files out of folders.
#include <filesystem>
#include <string>
#include <vector>

namespace sightline::io {

// The extensions each of assimp's importers claims (aiImporterDesc::mFileExtensions), lower
// case, without the dot, one list per importer in assimp's order.
const std::vector<std::vector<std::string>>& importer_extension_lists();

// The importers (indices into importer_extension_lists()) that claim `path` by its name, as
// Assimp::Importer::ReadFile decides: an importer claims a name that ends, case-insensitively,
// with ".EXT" for one of its extensions. With exactly one claimant only that importer reads the
// file; with none or several, every importer's signature check (CanRead) may run on it.
std::vector<std::size_t> importers_claiming(const std::filesystem::path& path);

// Every extension assimp's importers register (Assimp::Importer::GetExtensionList), lower case,
// without the dot ("obj", "mesh.xml"), plus the planar "geojson" and "wkt"; sorted.
std::vector<std::string> mesh_file_extensions();

// Whether a file found in a folder is worth loading: its name ends (case-insensitively) with one
// of mesh_file_extensions(), except those that, in a folder, almost always hold something else:
// animation- or camera-only formats (bvh, md5anim, md5camera, mot, vta), archives (pk3, zip)
// and generic .xml/.raw (assimp's Ogre/Irrlicht/raw readers still get *.mesh.xml, *.irrmesh).
bool is_mesh_file_name(const std::filesystem::path& path);

}  // namespace sightline::io
