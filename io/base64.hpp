#pragma once
// Base64 (RFC 4648, standard alphabet, '=' padding): binary glTF buffers embedded in text
// (path.gltf's data URI, the report's 3D scene).
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sightline::io {

std::string base64_encode(std::span<const std::uint8_t> bytes);

// The bytes of `text`; whitespace is skipped. Throws InputError("base64", ...) on any other
// byte outside the alphabet or a length that is not a whole number of 4-character groups.
std::vector<std::uint8_t> base64_decode(std::string_view text);

}  // namespace sightline::io
