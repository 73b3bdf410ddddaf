#pragma once
// A minimal zip writer (PKWARE APPNOTE 4.3, stored entries, no zip64) for building 3MF packages
// byte by byte: the zip precheck's tests (with deliberate defects) and the fuzz target of the
// 3MF model part, which wraps its input in an intact package so the fuzzer reaches assimp's
// 3MF XML reader (mutated compressed data would nearly always fail the CRC check first).
#include <cstdint>
#include <string>
#include <vector>

namespace sightline::fuzz {

// CRC-32 (IEEE 802.3, reflected, as zip uses) computed bit by bit: independent of zlib, which
// the code under test uses.
inline std::uint32_t reference_crc32(const std::string& data) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char c : data) {
    crc ^= c;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

struct ZipEntry {
  std::string name;
  std::string data;
  // Defects, all off by default.
  std::uint32_t crc_xor = 0;        // flips CRC bits in both headers
  std::uint32_t local_crc_xor = 0;  // flips CRC bits in the local header only
  std::uint32_t extra_size = 0;     // declared uncompressed size minus the real one
  std::uint16_t method = 0;         // 0 = stored (the data is written as is)
};

inline void put16(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 2; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}
inline void put32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}

// A zip archive (PKWARE APPNOTE 4.3: local headers + data, central directory, end record).
inline std::string zip(const std::vector<ZipEntry>& entries) {
  std::string out;
  std::string central;
  for (const auto& e : entries) {
    const std::uint32_t crc = reference_crc32(e.data) ^ e.crc_xor;
    const auto size = static_cast<std::uint32_t>(e.data.size());
    const auto offset = static_cast<std::uint32_t>(out.size());
    auto common = [&](std::string& h, std::uint32_t header_crc) {
      put16(h, 20);  // version needed
      put16(h, 0);   // flags
      put16(h, e.method);
      put32(h, 0);  // time, date
      put32(h, header_crc);
      put32(h, size);                 // compressed
      put32(h, size + e.extra_size);  // uncompressed
      put16(h, static_cast<std::uint32_t>(e.name.size()));
      put16(h, 0);  // extra field length
    };
    put32(out, 0x04034b50);
    common(out, crc ^ e.local_crc_xor);
    out += e.name + e.data;
    put32(central, 0x02014b50);
    put16(central, 20);  // version made by
    common(central, crc);
    put16(central, 0);  // comment length
    put16(central, 0);  // disk
    put16(central, 0);  // internal attributes
    put32(central, 0);  // external attributes
    put32(central, offset);
    central += e.name;
  }
  const auto cd_offset = static_cast<std::uint32_t>(out.size());
  out += central;
  put32(out, 0x06054b50);
  put16(out, 0);
  put16(out, 0);
  put16(out, static_cast<std::uint32_t>(entries.size()));
  put16(out, static_cast<std::uint32_t>(entries.size()));
  put32(out, static_cast<std::uint32_t>(central.size()));
  put32(out, cd_offset);
  put16(out, 0);
  return out;
}

// The relationship type of a 3MF package's root model part.
inline const std::string kStartType =
    "http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel";

// The package relationships (`_rels/.rels`) with one relationship, to `target`.
inline std::string rels(const std::string& target, const std::string& type = kStartType) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?><Relationships "
         "xmlns=\"http://schemas.openxmlformats.org/package/2006/relationships\"><Relationship "
         "Target=\"" + target + "\" Id=\"rel0\" Type=\"" + type + "\"/></Relationships>";
}

// `[Content_Types].xml` of a 3MF package.
inline const std::string kContentTypes =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?><Types "
    "xmlns=\"http://schemas.openxmlformats.org/package/2006/content-types\"><Default "
    "Extension=\"rels\" ContentType=\"application/vnd.openxmlformats-package.relationships+xml\"/>"
    "<Default Extension=\"model\" "
    "ContentType=\"application/vnd.ms-package.3dmanufacturing-3dmodel+xml\"/></Types>";

// The three parts of a minimal 3MF package around `model` (the root model part's XML).
inline std::vector<ZipEntry> package_3mf_entries(const std::string& model) {
  return {{"[Content_Types].xml", kContentTypes},
          {"_rels/.rels", rels("/3D/3dmodel.model")},
          {"3D/3dmodel.model", model}};
}

}  // namespace sightline::fuzz
