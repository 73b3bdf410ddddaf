#pragma once
// Binary glTF 2.0 (GLB): the glTF JSON and its one binary buffer in a single file, as the
// report's 3D view embeds its scene. A GLB is a 12-byte header ("glTF", version 2, total
// length), a JSON chunk padded with spaces to 4 bytes and a BIN chunk padded with zeros.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sightline::io {

// A glTF document being built: its JSON and the bytes of buffer 0. Views and accessors are
// appended to the JSON's bufferViews/accessors arrays; every view starts 4-byte aligned.
class GltfBuilder {
 public:
  GltfBuilder();

  // glTF component types and buffer-view targets.
  static constexpr int kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125,
                       kFloat = 5126;
  static constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

  // Appends `bytes` bytes as a new buffer view; returns its index. `target` as glTF's (none for
  // data the page reads itself).
  std::size_t add_view(const void* data, std::size_t bytes, std::optional<int> target = {});

  // An accessor over a whole view: `count` elements of `type` ("SCALAR", "VEC3", "VEC4").
  // min/max are required by glTF for POSITION; pass them there. Returns its index.
  std::size_t add_accessor(std::size_t view, int component_type, std::size_t count,
                           const char* type, bool normalized = false,
                           const std::vector<double>& min = {},
                           const std::vector<double>& max = {});

  nlohmann::ordered_json json;  // asset, scenes, nodes, meshes, ... (buffers set by glb())

  // The GLB file: the JSON (with buffers[0].byteLength) and the buffer.
  std::string glb() const;

 private:
  std::vector<std::uint8_t> bin_;
};

struct GlbContent {
  nlohmann::json json;
  std::vector<std::uint8_t> bin;  // empty when the file has no BIN chunk
};

// Reads a GLB back. Throws InputError(what, reason) for a bad magic, version, length or chunk.
GlbContent parse_glb(std::string_view bytes, const std::string& what = "glb");

}  // namespace sightline::io
