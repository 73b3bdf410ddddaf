#include "io/glb.hpp"

#include <cstring>

#include "core/error.hpp"

namespace sightline::io {
namespace {

constexpr std::uint32_t kMagic = 0x46546C67;      // "glTF"
constexpr std::uint32_t kJsonChunk = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kBinChunk = 0x004E4942;   // "BIN\0"

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}

std::uint32_t get_u32(std::string_view s, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i)
    v = v << 8 | static_cast<unsigned char>(s[at + static_cast<std::size_t>(i)]);
  return v;
}

std::size_t padded(std::size_t n) {
  return (n + 3) / 4 * 4;
}

}  // namespace

GltfBuilder::GltfBuilder() {
  json["asset"] = {{"version", "2.0"}, {"generator", "sightline"}};
  json["bufferViews"] = nlohmann::ordered_json::array();
  json["accessors"] = nlohmann::ordered_json::array();
}

std::size_t GltfBuilder::add_view(const void* data, std::size_t bytes, std::optional<int> target) {
  const std::size_t offset = bin_.size();
  bin_.resize(padded(offset + bytes), 0);
  if (bytes > 0) std::memcpy(bin_.data() + offset, data, bytes);
  nlohmann::ordered_json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}};
  if (target) view["target"] = *target;
  json["bufferViews"].push_back(std::move(view));
  return json["bufferViews"].size() - 1;
}

std::size_t GltfBuilder::add_accessor(std::size_t view, int component_type, std::size_t count,
                                      const char* type, bool normalized,
                                      const std::vector<double>& min,
                                      const std::vector<double>& max) {
  nlohmann::ordered_json a = {
      {"bufferView", view}, {"componentType", component_type}, {"count", count}, {"type", type}};
  if (normalized) a["normalized"] = true;
  if (!min.empty()) a["min"] = min;
  if (!max.empty()) a["max"] = max;
  json["accessors"].push_back(std::move(a));
  return json["accessors"].size() - 1;
}

std::string GltfBuilder::glb() const {
  nlohmann::ordered_json doc = json;
  if (!bin_.empty()) doc["buffers"] = {{{"byteLength", bin_.size()}}};
  if (doc["bufferViews"].empty()) doc.erase("bufferViews");
  if (doc["accessors"].empty()) doc.erase("accessors");
  std::string text = doc.dump();
  text.resize(padded(text.size()), ' ');
  const std::size_t total = 12 + 8 + text.size() + (bin_.empty() ? 0 : 8 + bin_.size());
  std::string out;
  out.reserve(total);
  put_u32(out, kMagic);
  put_u32(out, 2);
  put_u32(out, static_cast<std::uint32_t>(total));
  put_u32(out, static_cast<std::uint32_t>(text.size()));
  put_u32(out, kJsonChunk);
  out += text;
  if (!bin_.empty()) {
    put_u32(out, static_cast<std::uint32_t>(bin_.size()));
    put_u32(out, kBinChunk);
    out.append(reinterpret_cast<const char*>(bin_.data()), bin_.size());
  }
  return out;
}

GlbContent parse_glb(std::string_view bytes, const std::string& what) {
  if (bytes.size() < 20 || get_u32(bytes, 0) != kMagic)
    throw InputError(what, "not a binary glTF (no 'glTF' header)");
  if (get_u32(bytes, 4) != 2) throw InputError(what, "GLB version is not 2");
  if (get_u32(bytes, 8) != bytes.size())
    throw InputError(what, "the header's length " + std::to_string(get_u32(bytes, 8)) +
                               " differs from the file's " + std::to_string(bytes.size()));
  GlbContent out;
  bool have_json = false;
  for (std::size_t at = 12; at < bytes.size();) {
    if (at + 8 > bytes.size()) throw InputError(what, "a truncated chunk header");
    const std::size_t length = get_u32(bytes, at), type = get_u32(bytes, at + 4);
    if (length % 4 != 0 || at + 8 + length > bytes.size())
      throw InputError(what, "a chunk of bad length " + std::to_string(length));
    const std::string_view body = bytes.substr(at + 8, length);
    if (!have_json) {
      if (type != kJsonChunk) throw InputError(what, "the first chunk is not JSON");
      try {
        out.json = nlohmann::json::parse(body);
      } catch (const nlohmann::json::exception& e) {
        throw InputError(what, std::string("the JSON chunk does not parse: ") + e.what());
      }
      have_json = true;
    } else if (type == kBinChunk && out.bin.empty()) {
      out.bin.assign(body.begin(), body.end());
    }
    at += 8 + length;
  }
  if (!have_json) throw InputError(what, "no JSON chunk");
  return out;
}

}  // namespace sightline::io
