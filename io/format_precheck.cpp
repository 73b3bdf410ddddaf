#include "io/format_precheck.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/ascii_lower.hpp"
#include "io/collada_precheck.hpp"
#include "io/fbx_precheck.hpp"
#include "io/gltf_precheck.hpp"
#include "io/zip_precheck.hpp"

namespace sightline::io {
namespace {

// Headers are small; 64 KiB covers any sane OFF or PLY header (long PLY comments included).
constexpr std::size_t kPrecheckHeaderBytes = 64 * 1024;

// Parses a non-negative decimal count; false if `tok` is not one. Saturates instead of wrapping.
bool parse_count(const std::string& tok, double& out) {
  if (tok.empty()) return false;
  double v = 0.0;
  for (char c : tok) {
    if (c < '0' || c > '9') return false;
    v = v * 10.0 + (c - '0');
  }
  out = v;
  return true;
}

[[noreturn]] void implausible(const std::filesystem::path& path, const std::string& what,
                              double needed, std::uintmax_t size) {
  std::ostringstream msg;
  msg.precision(15);
  msg << "the header declares " << what << ", which needs at least " << needed
      << " bytes, but the file has only " << size << " (corrupt header?)";
  throw InputError(path.string(), msg.str());
}

// Faces are at least one triangle each, so this many faces already exceed the limit.
void check_face_limit(const std::filesystem::path& path, double faces, std::size_t max_triangles) {
  if (faces > static_cast<double>(max_triangles)) {
    std::ostringstream msg;
    msg.precision(15);
    msg << "the header declares " << faces << " faces, more than the allowed " << max_triangles
        << " triangles; raise the limit with --max-triangles to load it";
    throw InputError(path.string(), msg.str());
  }
}

// ASCII OFF body: every face line lists as many indices as it declares, each below the vertex
// count. assimp 5.2 reads past the end of a short face line (fuzzing found a SEGV:
// tests/data/crashers/off_face_past_end.off). Lines are counted after the header line that
// holds the face count; blank and comment lines are skipped.
void check_off_faces(const std::filesystem::path& path, std::size_t vertices, std::size_t faces) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t number = 0;
  int header_tokens = 0;  // keyword (optional) + vertex count + face count
  bool in_body = false;
  std::size_t vertex_lines = 0, face_lines = 0;
  while (face_lines < faces && std::getline(in, line)) {
    ++number;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    if (!in_body) {
      std::string w;
      while (words >> w) {
        if (header_tokens == 0 && w.find("OFF") != std::string::npos) continue;
        if (++header_tokens == 2) break;  // the face count: the rest of this line is edges
      }
      in_body = header_tokens >= 2;
      continue;
    }
    std::string first;
    if (!(words >> first)) continue;  // blank line
    if (vertex_lines < vertices) {
      ++vertex_lines;
      continue;
    }
    ++face_lines;
    char* end = nullptr;
    const unsigned long long n = std::strtoull(first.c_str(), &end, 10);
    if (end == first.c_str() || *end != '\0') {
      throw InputError(path.string(), "line " + std::to_string(number) +
                                          ": a face must start with its vertex count");
    }
    for (unsigned long long k = 0; k < n; ++k) {
      std::string index;
      if (!(words >> index)) {
        throw InputError(path.string(), "line " + std::to_string(number) + ": the face declares " +
                                            std::to_string(n) + " vertices but lists " +
                                            std::to_string(k));
      }
      const unsigned long long v = std::strtoull(index.c_str(), &end, 10);
      if (end == index.c_str() || *end != '\0' || v >= vertices) {
        throw InputError(path.string(), "line " + std::to_string(number) + ": vertex index '" +
                                            index + "' is not below the vertex count " +
                                            std::to_string(vertices));
      }
    }
  }
  if (face_lines < faces) {
    throw InputError(path.string(), "the header declares " + std::to_string(faces) +
                                        " faces but the file holds " +
                                        std::to_string(face_lines));
  }
}

// OFF: [ST][C][N][4][n]OFF [dim] nVertices nFaces nEdges, '#' comments allowed before.
void check_off(const std::filesystem::path& path, const std::string& head, std::uintmax_t size,
               std::size_t max_triangles) {
  std::vector<std::string> tokens;
  std::istringstream in(head);
  std::string line;
  while (tokens.size() < 6 && std::getline(in, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::string w;
    while (tokens.size() < 6 && words >> w) tokens.push_back(w);
  }
  // assimp reads counts glued to the keyword ("OFF3333 4 0") as counts, so split them off
  // (found by fuzzing: tests/data/crashers/off_glued_count.off allocated 4 GB).
  if (!tokens.empty()) {
    const auto kw = tokens[0].find("OFF");
    if (kw != std::string::npos && kw + 3 < tokens[0].size()) {
      tokens.insert(tokens.begin() + 1, tokens[0].substr(kw + 3));
      tokens[0].resize(kw + 3);
    }
  }
  std::size_t i = 0;
  if (i < tokens.size() && tokens[i].size() >= 3 &&
      tokens[i].compare(tokens[i].size() - 3, 3, "OFF") == 0) {
    const bool has_dimension = tokens[i].find('n') != std::string::npos;
    ++i;
    if (has_dimension) ++i;
  }
  double vertices = 0.0, faces = 0.0;
  if (i + 1 >= tokens.size() || !parse_count(tokens[i], vertices) ||
      !parse_count(tokens[i + 1], faces)) {
    return;  // not a header we understand; assimp will say what is wrong
  }
  if (vertices + faces > static_cast<double>(size)) {
    std::ostringstream what;
    what.precision(15);
    what << vertices << " vertices and " << faces << " faces";
    implausible(path, what.str(), vertices + faces, size);
  }
  check_face_limit(path, faces, max_triangles);
  if (head.find("BINARY") == std::string::npos) {
    check_off_faces(path, static_cast<std::size_t>(vertices), static_cast<std::size_t>(faces));
  }
}

std::size_t ply_type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" ||
      t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 1;  // unknown type: assume the least, so the check never refuses a valid file
}

// Whether `head` has an `end_header` keyword on its own line start, followed by white space
// ("end_header$junk" is not one for assimp, which then reads on forever).
bool has_end_header_line(const std::string& head) {
  const std::string key = "\nend_header";
  for (auto p = head.find(key); p != std::string::npos; p = head.find(key, p + 1)) {
    const auto q = p + key.size();
    if (q < head.size() && std::isspace(static_cast<unsigned char>(head[q]))) return true;
  }
  return false;
}

// PLY: every element needs, per instance, one byte per property (ASCII: one character) or its
// binary size (a list at least its count field).
void check_ply(const std::filesystem::path& path, const std::string& head, std::uintmax_t size,
               std::size_t max_triangles) {
  // assimp's PLY reader never returns on a header without an end_header line (found by
  // fuzzing: tests/data/crashers/ply_no_end_header*.ply), so that is refused first.
  if (!has_end_header_line(head)) {
    throw InputError(path.string(), head.size() < kPrecheckHeaderBytes
                                        ? "the PLY header has no end_header line (truncated file?)"
                                        : "no PLY end_header in the first " +
                                              std::to_string(kPrecheckHeaderBytes / 1024) +
                                              " KiB (header too long or file corrupt)");
  }
  std::istringstream in(head);
  std::string line;
  bool binary = false;
  struct Element {
    std::string name;
    double count = 0.0;
    double min_bytes = 0.0;  // per instance
  };
  std::vector<Element> elements;
  bool ended = false;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "format") {
      std::string fmt;
      words >> fmt;
      binary = fmt.rfind("binary", 0) == 0;
    } else if (key == "element") {
      Element e;
      std::string count;
      words >> e.name >> count;
      if (!parse_count(count, e.count)) return;
      elements.push_back(e);
    } else if (key == "property" && !elements.empty()) {
      std::string type;
      words >> type;
      if (type == "list") words >> type;  // the count type is the minimum a list occupies
      elements.back().min_bytes += binary ? static_cast<double>(ply_type_size(type)) : 1.0;
    } else if (key == "end_header") {
      ended = true;
      break;
    }
  }
  if (!ended) return;
  double needed = 0.0;
  std::ostringstream what;
  what.precision(15);
  for (const auto& e : elements) {
    needed += e.count * e.min_bytes;
    if (e.count > 0) what << (what.tellp() > 0 ? ", " : "") << e.count << " " << e.name;
  }
  if (needed > static_cast<double>(size)) implausible(path, what.str(), needed, size);
  for (const auto& e : elements) {
    if (e.name == "face") check_face_limit(path, e.count, max_triangles);
  }
}

// Binary STL: 80-byte header, uint32 little-endian count, 50 bytes per triangle. Only a file
// whose size matches that layout exactly is taken as binary (ASCII STL has no count).
void check_stl(const std::filesystem::path& path, const std::string& head, std::uintmax_t size,
               std::size_t max_triangles) {
  if (head.size() < 84) return;
  std::uint32_t n = 0;
  for (int i = 3; i >= 0; --i) n = (n << 8) | static_cast<unsigned char>(head[80 + i]);
  if (size == 84 + 50 * static_cast<std::uintmax_t>(n)) {
    check_face_limit(path, static_cast<double>(n), max_triangles);
  }
}

// OBJ: one pass over the lines, looking only at `f` statements. Continuation lines ('\\' at the
// end) are rare in faces and would only hide an empty face, never invent one.
void check_obj(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::size_t i = line.find_first_not_of(" \t");
    if (i == std::string::npos || line[i] != 'f') continue;
    ++i;
    if (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') continue;
    const auto rest = line.find_first_not_of(" \t\r", i);
    if (rest == std::string::npos || line[rest] == '#') {
      throw InputError(path.string(),
                       "line " + std::to_string(number) + ": face statement with no vertices");
    }
  }
}

}  // namespace

void precheck_format(const std::filesystem::path& path, std::uintmax_t file_size,
                     std::size_t max_triangles) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return;
  std::string head(kPrecheckHeaderBytes, '\0');
  f.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(f.gcount()));
  const std::string ext = ascii_lower(path.extension().string());
  if (ZipCheck zip; zip_check_for(path, zip)) precheck_zip(path, zip);
  if (fbx_check_for(path, head)) precheck_fbx(path);
  if (ext == ".obj") {
    check_obj(path);
  } else if (ext == ".off") {
    check_off(path, head, file_size, max_triangles);
  } else if (ext == ".stl") {
    check_stl(path, head, file_size, max_triangles);
  } else if (ext == ".gltf" || ext == ".glb") {
    precheck_gltf(path, head, file_size, ext == ".glb");
  } else if (ext == ".dae") {
    precheck_collada(path);
  } else if (ascii_lower(head.substr(0, 3)) ==
             "ply") {  // assimp takes "Ply" too (fuzzing found it)
    check_ply(path, head, file_size, max_triangles);
  }
}

}  // namespace sightline::io
