#include "io/ply_header.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>

#include "core/error.hpp"

namespace sightline::io {
namespace {

// A header longer than this is not one we read (format_precheck refuses those already).
constexpr std::size_t kPlyHeaderBytes = 64 * 1024;
constexpr std::size_t kChunk = 1 << 20;

std::optional<PlyType> parse_type(const std::string& t) {
  if (t == "char" || t == "int8") return PlyType::Int8;
  if (t == "uchar" || t == "uint8") return PlyType::UInt8;
  if (t == "short" || t == "int16") return PlyType::Int16;
  if (t == "ushort" || t == "uint16") return PlyType::UInt16;
  if (t == "int" || t == "int32") return PlyType::Int32;
  if (t == "uint" || t == "uint32") return PlyType::UInt32;
  if (t == "float" || t == "float32") return PlyType::Float32;
  if (t == "double" || t == "float64") return PlyType::Float64;
  return std::nullopt;
}

bool is_integer(PlyType t) {
  return t != PlyType::Float32 && t != PlyType::Float64;
}

bool is_unsigned(PlyType t) {
  return t == PlyType::UInt8 || t == PlyType::UInt16 || t == PlyType::UInt32;
}

bool host_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace

std::size_t ply_type_size(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8:
      return 1;
    case PlyType::Int16:
    case PlyType::UInt16:
      return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      return 8;
  }
  return 1;
}

std::optional<std::size_t> PlyElement::find(const std::string& wanted) const {
  for (std::size_t i = 0; i < properties.size(); ++i) {
    if (properties[i].name == wanted) return i;
  }
  return std::nullopt;
}

const PlyElement* PlyHeader::find(const std::string& wanted) const {
  for (const auto& e : elements) {
    if (e.name == wanted) return &e;
  }
  return nullptr;
}

std::optional<PlyHeader> read_ply_header(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return std::nullopt;
  std::string head(kPlyHeaderBytes, '\0');
  f.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(f.gcount()));
  if (head.size() < 3 || std::tolower(static_cast<unsigned char>(head[0])) != 'p' ||
      std::tolower(static_cast<unsigned char>(head[1])) != 'l' ||
      std::tolower(static_cast<unsigned char>(head[2])) != 'y') {
    return std::nullopt;
  }
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return std::nullopt;

  PlyHeader h;
  h.file_size = size;
  bool have_format = false;
  std::size_t pos = 0;
  bool first = true;
  while (true) {
    const auto nl = head.find('\n', pos);
    if (nl == std::string::npos) return std::nullopt;  // no end_header in reach
    std::string line = head.substr(pos, nl - pos);
    pos = nl + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (first) {
      first = false;
      continue;  // the "ply" magic line
    }
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "format") {
      std::string fmt;
      words >> fmt;
      if (fmt == "ascii") {
        h.format = PlyFormat::Ascii;
      } else if (fmt == "binary_little_endian") {
        h.format = PlyFormat::BinaryLittleEndian;
      } else if (fmt == "binary_big_endian") {
        h.format = PlyFormat::BinaryBigEndian;
      } else {
        return std::nullopt;
      }
      have_format = true;
    } else if (key == "element") {
      PlyElement e;
      std::string count;
      words >> e.name >> count;
      if (e.name.empty() || !parse_header_count(count, e.count)) return std::nullopt;
      h.elements.push_back(e);
    } else if (key == "property") {
      if (h.elements.empty()) return std::nullopt;
      PlyProperty p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type;
        const auto ct = parse_type(count_type);
        const auto it = parse_type(item_type);
        if (!ct || !it || !is_integer(*ct)) return std::nullopt;
        p.is_list = true;
        p.count_type = *ct;
        p.type = *it;
      } else {
        const auto t = parse_type(type);
        if (!t) return std::nullopt;
        p.type = *t;
      }
      words >> p.name;
      h.elements.back().properties.push_back(p);
    } else if (key == "end_header") {
      break;
    }
    // Other lines (comment, obj_info, and free text some exporters write, as Blender's
    // "Created by ..." in assimp-testmodels' Wuson.ply) are skipped, as assimp skips them.
  }
  if (!have_format) return std::nullopt;
  h.body_offset = pos;

  // Every row needs some bytes: refuse counts the file cannot back before anyone allocates.
  const double body = static_cast<double>(size) - static_cast<double>(h.body_offset);
  double needed = 0.0;
  std::ostringstream what;
  what.precision(15);
  for (const auto& e : h.elements) {
    double row = 0.0;
    for (const auto& p : e.properties) {
      if (h.format == PlyFormat::Ascii) {
        row += 1.0;
      } else {
        row += static_cast<double>(ply_type_size(p.is_list ? p.count_type : p.type));
      }
    }
    needed += static_cast<double>(e.count) * row;
    if (e.count > 0) what << (what.tellp() > 0 ? ", " : "") << e.count << " " << e.name;
  }
  if (needed > body) {
    std::ostringstream msg;
    msg.precision(15);
    msg << "the PLY header declares " << what.str() << ", which need at least " << needed
        << " bytes, but the body has only " << std::max(body, 0.0) << " (corrupt header?)";
    throw InputError(path.string(), msg.str());
  }
  return h;
}

PlyBodyReader::PlyBodyReader(const std::filesystem::path& path, const PlyHeader& header)
    : file_(path.string()),
      format_(header.format),
      file_size_(header.file_size),
      in_(path, std::ios::binary),
      position_(header.body_offset) {
  if (!in_) throw InputError(file_, "cannot be opened for reading");
  in_.seekg(static_cast<std::streamoff>(header.body_offset));
}

void PlyBodyReader::fail(const PlyElement& element, std::uint64_t row,
                         const std::string& what) const {
  throw InputError(file_,
                   "element '" + element.name + "' row " + std::to_string(row) + ": " + what);
}

// Ensures `bytes` unread bytes in the buffer; false at the end of the file.
bool PlyBodyReader::fill(std::size_t bytes) {
  if (buffer_.size() - buffer_pos_ >= bytes) return true;
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(buffer_pos_));
  buffer_pos_ = 0;
  const std::size_t old = buffer_.size();
  buffer_.resize(old + std::max(kChunk, bytes));
  in_.read(buffer_.data() + old, static_cast<std::streamsize>(buffer_.size() - old));
  buffer_.resize(old + static_cast<std::size_t>(in_.gcount()));
  return buffer_.size() >= bytes;
}

bool PlyBodyReader::next_token(std::string& token) {
  token.clear();
  while (true) {
    if (!fill(1)) return false;
    const char c = buffer_[buffer_pos_];
    if (!std::isspace(static_cast<unsigned char>(c))) break;
    ++buffer_pos_;
    ++position_;
  }
  bool too_long = false;
  while (fill(1)) {
    const char c = buffer_[buffer_pos_];
    if (std::isspace(static_cast<unsigned char>(c))) break;
    if (token.size() < 64) {
      token.push_back(c);
    } else {
      too_long = true;  // no number is this long: consumed whole, then refused by the caller
    }
    ++buffer_pos_;
    ++position_;
  }
  if (too_long) token = token.substr(0, 16) + "...";
  return true;
}

double PlyBodyReader::read_value(PlyType type, const PlyElement& element, std::uint64_t row) {
  if (format_ == PlyFormat::Ascii) {
    std::string tok;
    if (!next_token(tok)) fail(element, row, "the file ends inside this row");
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0') fail(element, row, "'" + tok + "' is not a number");
    return v;
  }
  const std::size_t n = ply_type_size(type);
  if (!fill(n)) fail(element, row, "the file ends inside this row");
  unsigned char b[8] = {};
  std::memcpy(b, buffer_.data() + buffer_pos_, n);
  buffer_pos_ += n;
  position_ += n;
  const bool file_little = format_ == PlyFormat::BinaryLittleEndian;
  if (file_little != host_is_little_endian()) std::reverse(b, b + n);
  switch (type) {
    case PlyType::Int8: {
      std::int8_t v;
      std::memcpy(&v, b, 1);
      return v;
    }
    case PlyType::UInt8:
      return b[0] == 0xFF ? -1.0 : b[0];
    case PlyType::Int16: {
      std::int16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    case PlyType::UInt16: {
      std::uint16_t v;
      std::memcpy(&v, b, 2);
      return v == 0xFFFF ? -1.0 : v;
    }
    case PlyType::Int32: {
      std::int32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case PlyType::UInt32: {
      std::uint32_t v;
      std::memcpy(&v, b, 4);
      return v == 0xFFFFFFFFu ? -1.0 : v;
    }
    case PlyType::Float32: {
      float v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case PlyType::Float64: {
      double v;
      std::memcpy(&v, b, 8);
      return v;
    }
  }
  return 0.0;
}

std::int64_t PlyBodyReader::read_integer(PlyType type, const PlyElement& element,
                                         std::uint64_t row) {
  const double v = read_value(type, element, row);
  if (!std::isfinite(v) || v != std::floor(v) || std::fabs(v) > 9.0e15) {
    std::ostringstream msg;
    msg << "an index or count (" << v << ") is not an integer";
    fail(element, row, msg.str());
  }
  if (is_unsigned(type) && format_ == PlyFormat::Ascii && v < 0 && v != -1.0) {
    fail(element, row, "a negative value in an unsigned property");
  }
  return static_cast<std::int64_t>(v);
}

double PlyBodyReader::scalar(const PlyElement& element, std::uint64_t row,
                             const PlyProperty& property) {
  return read_value(property.type, element, row);
}

void PlyBodyReader::list(const PlyElement& element, std::uint64_t row, const PlyProperty& property,
                         std::vector<std::int64_t>& items) {
  items.clear();
  const std::int64_t n = read_integer(property.count_type, element, row);
  if (n < 0) fail(element, row, "list '" + property.name + "' has a negative length");
  const std::uint64_t left = file_size_ > position_ ? file_size_ - position_ : 0;
  const std::uint64_t item_bytes =
      format_ == PlyFormat::Ascii ? 1 : static_cast<std::uint64_t>(ply_type_size(property.type));
  if (static_cast<std::uint64_t>(n) > left / item_bytes) {
    fail(element, row,
         "list '" + property.name + "' declares " + std::to_string(n) + " items, more than the " +
             std::to_string(left) + " bytes left in the file can hold");
  }
  items.reserve(static_cast<std::size_t>(n));
  for (std::int64_t k = 0; k < n; ++k) items.push_back(read_integer(property.type, element, row));
}

void PlyBodyReader::skip(const PlyElement& element, std::uint64_t row,
                         const PlyProperty& property) {
  if (format_ == PlyFormat::Ascii && !property.is_list) {
    std::string tok;  // not converted: skipping ASCII rows is most of a header count's cost
    if (!next_token(tok)) fail(element, row, "the file ends inside this row");
    return;
  }
  if (!property.is_list) {
    (void)read_value(property.type, element, row);
    return;
  }
  // Skipped lists may hold floats (texture coordinates): read them as values, not indices.
  const std::int64_t n = read_integer(property.count_type, element, row);
  if (n < 0) fail(element, row, "list '" + property.name + "' has a negative length");
  for (std::int64_t k = 0; k < n; ++k) (void)read_value(property.type, element, row);
}

void PlyBodyReader::skip_row(const PlyElement& element, std::uint64_t row) {
  for (const auto& p : element.properties) skip(element, row, p);
}

bool parse_header_count(const std::string& tok, std::uint64_t& out) {
  if (tok.empty() || tok.size() > 19) return false;
  std::uint64_t v = 0;
  for (char c : tok) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  out = v;
  return true;
}

}  // namespace sightline::io
