#include "io/fbx_precheck.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "io/mesh_formats.hpp"

namespace sightline::io {
namespace {

bool base64_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '+' ||
         c == '/';
}

std::string describe_byte(char c) {
  const auto b = static_cast<unsigned char>(c);
  std::string out = "byte " + std::to_string(b);
  if (b > 32 && b < 127) out = std::string("'") + c + "', " + out;
  return out;
}

// What is wrong with the text between one Content token's quotes, or "" when assimp's decoder
// yields exactly the size it allocated from the length. For a token of length 4k+r with p
// trailing '=' (p <= 2) and valid characters, that allocation is 3k + floor(3r/4) - p and the
// decoder yields floor(6(4k + r - p)/8) bytes: the two agree for r = 0 (any p) and for r = 2, 3
// without padding (unpadded base64), and differ for r = 1 with p = 1 and for r = 1, 2 with p = 2.
// We accept exactly standard base64 plus unpadded tails, which is a subset of the agreeing cases.
std::string base64_defect(std::string_view s) {
  std::size_t pad = 0;
  while (pad < 2 && pad < s.size() && s[s.size() - 1 - pad] == '=') ++pad;
  for (std::size_t i = 0; i + pad < s.size(); ++i) {
    if (!base64_char(s[i])) {
      return "character " + std::to_string(i + 1) + " (" + describe_byte(s[i]) +
             ") is not a base64 character";
    }
  }
  if (pad > 0 && s.size() % 4 != 0) {
    return "it has '=' padding but " + std::to_string(s.size()) +
           " characters, not a multiple of 4";
  }
  if (s.size() % 4 == 1) {
    return "its length, " + std::to_string(s.size()) +
           " characters, is one more than a multiple of 4";
  }
  return {};
}

}  // namespace

bool fbx_check_for(const std::filesystem::path& path, const std::string& head) {
  const std::vector<std::size_t> claims = importers_claiming(path);
  if (claims.size() == 1) {
    const auto& exts = importer_extension_lists()[claims.front()];
    return std::find(exts.begin(), exts.end(), "fbx") != exts.end();
  }
  // FBXImporter::CanRead: "fbx" anywhere in the first 200 bytes, case-insensitively, NULs
  // dropped (assimp's SearchFileHeaderForToken).
  std::string start = head.substr(0, 200);
  start.erase(std::remove(start.begin(), start.end(), '\0'), start.end());
  std::transform(start.begin(), start.end(), start.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return start.find("fbx") != std::string::npos;
}

void precheck_fbx(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  if (text.rfind("Kaydara FBX Binary", 0) == 0) return;  // binary content is raw bytes
  // Tokens as assimp's ASCII tokenizer splits them: ';' comments to the end of the line, quoted
  // strings (no escapes), separators ',' '{' '}', and bare words, which are keys when ':'
  // follows. A Content element's data are the tokens after its key, up to the next key or brace.
  constexpr std::string_view kSpecial = " \t\r\n,{}\";:";
  const std::size_t n = text.size();
  std::size_t line = 1;
  bool in_content = false;
  std::size_t i = 0;
  while (i < n) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == ';') {
      i = std::min(text.find('\n', i), n);
    } else if (c == ' ' || c == '\t' || c == '\r' || c == ',') {
      ++i;
    } else if (c == '{' || c == '}') {
      in_content = false;
      ++i;
    } else if (c == '"') {
      const std::size_t close = text.find('"', i + 1);
      if (close == std::string::npos) return;  // unterminated: assimp's tokenizer refuses it
      if (in_content) {
        const std::string defect =
            base64_defect(std::string_view(text).substr(i + 1, close - i - 1));
        if (!defect.empty()) {
          throw InputError(path.string(),
                           "line " + std::to_string(line) +
                               ": the embedded content (Content) is not valid base64: " + defect);
        }
      }
      line += static_cast<std::size_t>(std::count(text.begin() + static_cast<std::ptrdiff_t>(i),
                                                  text.begin() + static_cast<std::ptrdiff_t>(close),
                                                  '\n'));
      i = close + 1;
    } else {
      std::size_t j = i;
      while (j < n && kSpecial.find(text[j]) == std::string_view::npos) ++j;
      if (j < n && text[j] == ':') {
        in_content = std::string_view(text).substr(i, j - i) == "Content";
        i = j + 1;
      } else {
        if (in_content) {
          throw InputError(path.string(), "line " + std::to_string(line) +
                                              ": the embedded content (Content) holds a token "
                                              "that is not a quoted string");
        }
        i = j;
      }
    }
  }
}

}  // namespace sightline::io
