#pragma once
// File extensions and magic words compare case-blind: ASCII letters lowered, other bytes kept
// (no locale, so a name's UTF-8 bytes pass unchanged).
#include <string>

namespace sightline::io {

inline std::string ascii_lower(std::string s) {
  for (char& c : s) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return s;
}

}  // namespace sightline::io
