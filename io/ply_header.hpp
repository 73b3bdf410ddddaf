#pragma once
// The header of a PLY file (Turk's polygon file format) and a reader for its body, row by row.
// Used where assimp's PLY reader loses data (triangle strips, io/ply_strips.hpp) and to count
// what a PLY file declares (io/declared_faces.hpp). The reader bounds-checks everything against
// the file: a hostile header or body gives InputError naming the file, element and row, never an
// allocation the file's size cannot back.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace sightline::io {

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;  // lists only; always an integer type
  PlyType type = PlyType::Float32;      // the value's type (a list's item type)
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  // Index of the property called `name`, or nullopt.
  std::optional<std::size_t> find(const std::string& name) const;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  std::uint64_t body_offset = 0;  // bytes from the file's start to the first body byte
  std::uint64_t file_size = 0;
  // The element called `name`, or nullptr.
  const PlyElement* find(const std::string& name) const;
};

// Reads the header of `path`. Returns nullopt when the file does not start with "ply" (any
// case) or its header is not one this reader understands (unknown format or type, no
// end_header within 64 KiB): such files are left to assimp. Throws InputError when the header
// is well formed but declares more rows than the file's bytes can hold (each row needs at
// least one byte per property in ASCII, its fixed part in binary).
std::optional<PlyHeader> read_ply_header(const std::filesystem::path& path);

// Size in bytes of one binary value of type `t`.
std::size_t ply_type_size(PlyType t);

// A header count: decimal digits only (no sign, no space), at most 19 of them so it fits
// 64 bits. False for anything else; `out` is then unchanged.
bool parse_header_count(const std::string& tok, std::uint64_t& out);

// Reads the body of a PLY file one element row at a time, in file order. Values come out as
// double (scalars) or int64 (list items, list counts; a float list item is rounded toward
// zero only if it is integral, else an error). In binary files an unsigned value with all bits
// set (255 for uchar, 4294967295 for uint, ...) reads as -1, the restart marker of strips.
class PlyBodyReader {
 public:
  // Opens `path` at header.body_offset. Throws InputError if it cannot be opened.
  PlyBodyReader(const std::filesystem::path& path, const PlyHeader& header);

  // Reads the next property of the current row, which is the scalar `property`. Rows must be
  // read property by property in header order (the reader keeps no position within a row).
  double scalar(const PlyElement& element, std::uint64_t row, const PlyProperty& property);
  // Reads the next list property of the current row into `items` (cleared first). The count
  // is checked against the bytes left before anything is allocated. Precondition: a list.
  void list(const PlyElement& element, std::uint64_t row, const PlyProperty& property,
            std::vector<std::int64_t>& items);
  // Reads the next property of the current row, keeping nothing.
  void skip(const PlyElement& element, std::uint64_t row, const PlyProperty& property);
  // Reads one whole row, keeping nothing (for elements the caller does not use).
  void skip_row(const PlyElement& element, std::uint64_t row);

 private:
  [[noreturn]] void fail(const PlyElement& element, std::uint64_t row,
                         const std::string& what) const;
  double read_value(PlyType type, const PlyElement& element, std::uint64_t row);
  std::int64_t read_integer(PlyType type, const PlyElement& element, std::uint64_t row);
  bool next_token(std::string& token);
  bool fill(std::size_t bytes);

  std::string file_;
  PlyFormat format_;
  std::uint64_t file_size_;
  std::ifstream in_;
  std::uint64_t position_;  // bytes consumed from the file's start
  std::vector<char> buffer_;
  std::size_t buffer_pos_ = 0;
};

}  // namespace sightline::io
