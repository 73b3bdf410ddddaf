#include "io/zip_precheck.hpp"

#include <minizip/unzip.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <set>
#include <memory>
#include <type_traits>
#include <pugixml.hpp>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/mesh_formats.hpp"

namespace sightline::io {
namespace {

// The extensions of assimp 5.2's importers that read zips (ZipArchiveIOSystem users).
constexpr std::array<const char*, 3> kZipReaders{"3mf", "dae", "pk3"};

// assimp's name for a zip entry (ZipArchiveIOSystem::SimplifyFilename, minus its "/../" pass,
// which precheck_zip refuses): backslashes become slashes, leading '.' and '/' go.
std::string assimp_entry_name(std::string name) {
  std::replace(name.begin(), name.end(), '\\', '/');
  const std::size_t first = name.find_first_not_of("./");
  name.erase(0, first == std::string::npos ? name.size() : first);
  return name;
}

std::string hex32(unsigned long v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08lx", v & 0xFFFFFFFFUL);
  return buf;
}

struct ZipCloser {
  void operator()(unzFile z) const { unzClose(z); }
};
using Zip = std::unique_ptr<std::remove_pointer_t<unzFile>, ZipCloser>;

// Inflates the current entry in pieces; throws on anything that would make assimp's Extract
// fail or assert. Appends the data to `keep` when given.
void read_entry(const std::string& file, unzFile zip, const unz_file_info64& info,
                const std::string& name, std::string* keep) {
  const std::string what = "zip entry '" + name + "'";
  if (unzOpenCurrentFile(zip) != UNZ_OK) {
    throw InputError(file, what + " cannot be opened (compression method " +
                               std::to_string(info.compression_method) +
                               ", or its local header disagrees with the central directory)");
  }
  std::vector<char> buf(64 * 1024);
  unsigned long long total = 0;
  uLong crc = crc32(0L, Z_NULL, 0);
  int got = 0;
  while ((got = unzReadCurrentFile(zip, buf.data(), static_cast<unsigned>(buf.size()))) > 0) {
    crc = crc32(crc, reinterpret_cast<const Bytef*>(buf.data()), static_cast<uInt>(got));
    total += static_cast<unsigned>(got);
    if (keep != nullptr) keep->append(buf.data(), static_cast<std::size_t>(got));
  }
  const int closed = unzCloseCurrentFile(zip);
  if (got < 0) {
    throw InputError(file, what + ": its compressed data is corrupt (minizip error " +
                               std::to_string(got) + " after " + std::to_string(total) +
                               " bytes)");
  }
  if (total != info.uncompressed_size) {
    throw InputError(file, what + " inflates to " + std::to_string(total) +
                               " bytes, its directory entry says " +
                               std::to_string(info.uncompressed_size));
  }
  if (crc != info.crc) {
    throw InputError(file, what + ": CRC-32 mismatch (stored " + hex32(info.crc) +
                               ", data " + hex32(crc) + ")");
  }
  if (closed != UNZ_OK) {
    throw InputError(file, what + " cannot be read to its end (minizip error " +
                               std::to_string(closed) + ")");
  }
}

// The target of the 3MF start-part relationship in `_rels/.rels`, as assimp's
// D3MFOpcPackage finds it: the first <Relationship> under a top-level <Relationships> with
// non-empty Id, Type and Target and the 3MF model Type. Empty if there is none.
std::string start_part(const std::string& file, const std::string& rels) {
  pugi::xml_document doc;
  // assimp parses the text as a C string (load_string): a NUL ends it there too.
  const std::string text(rels.c_str());
  if (!doc.load_string(text.c_str(), pugi::parse_full)) {
    throw InputError(file, "zip entry '_rels/.rels' (the 3MF package relationships) is not "
                           "well-formed XML");
  }
  for (const pugi::xml_node top : doc.children("Relationships")) {
    for (const pugi::xml_node rel : top.children("Relationship")) {
      const std::string id = rel.attribute("Id").as_string();
      const std::string type = rel.attribute("Type").as_string();
      const std::string target = rel.attribute("Target").as_string();
      if (id.empty() || type.empty() || target.empty()) continue;
      if (type == "http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel") return target;
    }
  }
  return {};
}

}  // namespace

void precheck_zip(const std::filesystem::path& path, ZipCheck check) {
  const std::string file = path.string();
  const Zip zip(unzOpen64(path.c_str()));
  if (!zip) {
    if (check.zip_expected) {
      throw InputError(file, "not a zip archive (a 3MF file is a zip package), or its end of "
                             "central directory record is corrupt");
    }
    return;
  }
  // assimp's view of the archive: the simplified names of its non-empty entries (the first
  // entry of a name wins, as in assimp's map), and the text of `_rels/.rels`.
  std::set<std::string> names;
  bool has_rels = false;
  std::string rels;
  int step = unzGoToFirstFile(zip.get());
  std::size_t index = 0;
  for (; step == UNZ_OK; step = unzGoToNextFile(zip.get()), ++index) {
    unz_file_info64 info{};
    std::string name(65536, '\0');
    if (unzGetCurrentFileInfo64(zip.get(), &info, name.data(), static_cast<uLong>(name.size()),
                                nullptr, 0, nullptr, 0) != UNZ_OK) {
      break;
    }
    name.resize(std::min<std::size_t>(info.size_filename, name.size() - 1));
    std::string slashed = name;
    std::replace(slashed.begin(), slashed.end(), '\\', '/');
    if (slashed.find("/../") != std::string::npos) {
      throw InputError(file, "zip entry '" + name + "' has a '..' folder in its name");
    }
    if (info.uncompressed_size == 0) continue;  // assimp never opens empty entries
    // assimp skips names longer than its 256-byte buffer.
    const bool seen = info.size_filename <= 256 && names.insert(assimp_entry_name(name)).second;
    const bool is_rels = seen && assimp_entry_name(name) == "_rels/.rels";
    read_entry(file, zip.get(), info, name, is_rels ? &rels : nullptr);
    has_rels = has_rels || is_rels;
  }
  if (step != UNZ_END_OF_LIST_OF_FILE) {
    throw InputError(file, "zip central directory is corrupt at entry " + std::to_string(index));
  }

  if (!has_rels) {
    if (check.package_3mf) {
      throw InputError(file, "3MF package without '_rels/.rels' (the relationship that names its "
                             "model part)");
    }
    return;
  }
  std::string target = start_part(file, rels);
  if (target.empty()) {
    if (check.package_3mf) {
      throw InputError(file, "'_rels/.rels' has no 3MF start-part relationship (Type "
                             "http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel)");
    }
    return;  // assimp's 3MF reader refuses it with an exception, not an abort
  }
  const std::string named = target;
  // D3MFOpcPackage drops up to two leading slashes, then the archive simplifies the name.
  for (int i = 0; i < 2 && !target.empty() && target[0] == '/'; ++i) target.erase(0, 1);
  if (target.find("/../") != std::string::npos) {
    throw InputError(file, "the 3MF root model part '" + named +
                               "' named by '_rels/.rels' has a '..' folder in its name");
  }
  if (names.count(assimp_entry_name(target)) == 0) {
    throw InputError(file, "the 3MF root model part '" + named +
                               "' named by '_rels/.rels' is not in the package (or is empty)");
  }
}

bool zip_check_for(const std::filesystem::path& path, ZipCheck& check) {
  std::string name = path.filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const std::vector<std::size_t> claims = importers_claiming(path);
  const auto& lists = importer_extension_lists();
  const bool zip_reader = std::any_of(claims.begin(), claims.end(), [&](std::size_t i) {
    return std::any_of(lists[i].begin(), lists[i].end(), [](const std::string& e) {
      return std::find(kZipReaders.begin(), kZipReaders.end(), e) != kZipReaders.end();
    });
  });
  const bool is_3mf = name.size() > 4 && name.compare(name.size() - 4, 4, ".3mf") == 0;
  check.zip_expected = is_3mf;
  // With one claimant, only that importer reads the file; with none or several, every
  // importer's CanRead may run, 3MF's (which opens the package) among them.
  check.package_3mf = is_3mf;
  return claims.size() != 1 || zip_reader;
}

}  // namespace sightline::io
