#include "io/collada_precheck.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace sightline::io {
namespace {

bool list_char(char c) {
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == ' ' || c == '\t' || c == '\n' ||
         c == '\r';
}

}  // namespace

void precheck_collada(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  constexpr std::array<std::string_view, 5> kLists{"p", "vcount", "v", "h", "int_array"};
  std::size_t at = 0;
  while ((at = text.find('<', at)) != std::string::npos) {
    ++at;
    std::size_t name_end = at;
    while (name_end < text.size() && (std::isalnum(static_cast<unsigned char>(text[name_end])) ||
                                      text[name_end] == '_')) {
      ++name_end;
    }
    const std::string_view name(text.data() + at, name_end - at);
    if (std::find(kLists.begin(), kLists.end(), name) == kLists.end()) continue;
    if (name_end >= text.size() || (text[name_end] != '>' && !std::isspace(static_cast<unsigned char>(text[name_end])))) {
      continue;  // a longer name (e.g. <param>), or the end of the file
    }
    const std::size_t open_end = text.find('>', name_end);
    if (open_end == std::string::npos) return;  // truncated: assimp reports it
    if (text[open_end - 1] == '/') continue;    // <p/>: empty
    const std::size_t close = std::min(text.find('<', open_end + 1), text.size());
    for (std::size_t i = open_end + 1; i < close; ++i) {
      if (!list_char(text[i])) {
        const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(i), '\n');
        throw InputError(path.string(),
                         "line " + std::to_string(line) + ": <" + std::string(name) +
                             "> holds a character that is not part of a number (byte " +
                             std::to_string(static_cast<unsigned char>(text[i])) + ")");
      }
    }
    at = close;
  }
}

}  // namespace sightline::io
