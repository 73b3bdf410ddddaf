#include "io/gltf_precheck.hpp"

#include <nlohmann/json.hpp>

#include <cstring>
#include <fstream>
#include <vector>

#include "core/error.hpp"

namespace sightline::io {
namespace {

constexpr std::size_t kMaxDepth = 64;
// JSON text larger than this is passed to assimp unchecked (parsing it twice costs memory).
constexpr std::uintmax_t kMaxJsonBytes = 256u << 20;

std::uint32_t le32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s[at + static_cast<std::size_t>(i)]);
  return v;
}

// Deepest nesting of [ and { outside strings.
std::size_t nesting_depth(const std::string& text) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

void check_json(const std::filesystem::path& path, const std::string& text) {
  const std::size_t depth = nesting_depth(text);
  if (depth > kMaxDepth) {
    throw InputError(path.string(), "the glTF JSON nests " + std::to_string(depth) +
                                        " levels deep (more than " + std::to_string(kMaxDepth) +
                                        "; corrupt file?)");
  }
  // assimp's JSON reader takes strings that are not UTF-8, nlohmann's refuses them: bytes above
  // 0x7F can only be inside strings, so they are masked (the keys checked here are ASCII).
  std::string ascii = text;
  for (char& c : ascii) {
    if (static_cast<unsigned char>(c) > 0x7F) c = '?';
  }
  const auto doc = nlohmann::json::parse(ascii, nullptr, /*allow_exceptions=*/false);
  if (!doc.is_object()) return;  // not JSON we understand: assimp reports it
  const auto skins = doc.find("skins");
  const auto nodes = doc.find("nodes");
  if (skins == doc.end() || !skins->is_array() || nodes == doc.end() || !nodes->is_array()) return;
  // Only skins a node uses are imported (an unused one loads fine).
  for (const auto& node : *nodes) {
    if (!node.is_object() || !node.contains("skin") || !node["skin"].is_number_unsigned()) continue;
    const auto i = node["skin"].get<std::size_t>();
    if (i < skins->size() && (*skins)[i].is_object() && !(*skins)[i].contains("inverseBindMatrices")) {
      throw InputError(path.string(),
                       "skin " + std::to_string(i) +
                           " has no inverseBindMatrices, which the glTF importer (assimp 5.2) "
                           "cannot read (it crashes); add them or remove the skin");
    }
  }
}

std::string read_range(const std::filesystem::path& path, std::uintmax_t offset, std::uintmax_t n) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(offset));
  std::string s(static_cast<std::size_t>(n), '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

}  // namespace

void precheck_gltf(const std::filesystem::path& path, const std::string& head,
                   std::uintmax_t file_size, bool binary) {
  if (!binary) {
    if (file_size <= kMaxJsonBytes) check_json(path, read_range(path, 0, file_size));
    return;
  }
  // GLB: magic "glTF", version, total length, then chunks (length, type, data); the first
  // chunk is the JSON.
  if (head.size() < 20 || head.compare(0, 4, "glTF") != 0) return;  // assimp reports it
  const std::uint32_t total = le32(head, 8), json_length = le32(head, 12);
  if (total > file_size) {
    throw InputError(path.string(), "the GLB header declares " + std::to_string(total) +
                                        " bytes, but the file has only " +
                                        std::to_string(file_size) + " (truncated?)");
  }
  if (static_cast<std::uintmax_t>(json_length) + 20 > total) {
    throw InputError(path.string(), "the GLB JSON chunk declares " + std::to_string(json_length) +
                                        " bytes, more than the file's " +
                                        std::to_string(total) + " (corrupt header?)");
  }
  if (le32(head, 16) != 0x4E4F534Au) return;  // not a "JSON" chunk: assimp reports it
  if (json_length <= kMaxJsonBytes) check_json(path, read_range(path, 20, json_length));
}

}  // namespace sightline::io
