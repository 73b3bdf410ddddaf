#include "io/planar_wkt.hpp"

#include <cctype>
#include <charconv>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace sightline::io {

namespace {

// A small recursive-descent reader over the WKT text.
class Reader {
 public:
  Reader(std::string_view text, const std::string& name) : s_(text), name_(name) {}

  bool at_end() {
    skip();
    return i_ >= s_.size();
  }
  void skip() {
    while (i_ < s_.size() && (std::isspace(static_cast<unsigned char>(s_[i_])) || s_[i_] == ';')) ++i_;
  }
  std::string word() {
    skip();
    std::string w;
    while (i_ < s_.size() && std::isalpha(static_cast<unsigned char>(s_[i_])))
      w += static_cast<char>(std::toupper(static_cast<unsigned char>(s_[i_++])));
    return w;
  }
  bool peek(char c) {
    skip();
    return i_ < s_.size() && s_[i_] == c;
  }
  void expect(char c) {
    if (!peek(c)) fail(std::string("expected '") + c + "'");
    ++i_;
  }
  double number() {
    skip();
    std::size_t j = i_;
    while (j < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[j])) || s_[j] == '-' ||
                             s_[j] == '+' || s_[j] == '.' || s_[j] == 'e' || s_[j] == 'E'))
      ++j;
    double v = 0.0;
    const auto r = std::from_chars(s_.data() + i_, s_.data() + j, v);
    if (r.ec != std::errc() || r.ptr != s_.data() + j || j == i_) fail("expected a number");
    i_ = j;
    return v;
  }
  [[noreturn]] void fail(const std::string& what) {
    throw InputError(name_, "WKT: " + what + " at character " + std::to_string(i_));
  }

  std::vector<Vec2> ring() {
    std::vector<Vec2> pts;
    expect('(');
    for (;;) {
      const double x = number();
      const double y = number();
      while (!peek(',') && !peek(')')) number();  // Z / M ordinates
      pts.emplace_back(x, y);
      if (peek(',')) {
        ++i_;
        continue;
      }
      expect(')');
      return pts;
    }
  }
  PlanarPolygon polygon() {
    PlanarPolygon poly;
    expect('(');
    poly.outer = ring();
    while (peek(',')) {
      ++i_;
      poly.holes.push_back(ring());
    }
    expect(')');
    return poly;
  }

 private:
  std::string_view s_;
  const std::string& name_;
  std::size_t i_ = 0;
};

}  // namespace

std::vector<PlanarPolygon> parse_planar_wkt(std::string_view text, const std::string& name) {
  Reader r(text, name);
  std::vector<PlanarPolygon> out;
  while (!r.at_end()) {
    const std::string kind = r.word();
    if (kind != "POLYGON" && kind != "MULTIPOLYGON")
      r.fail(kind.empty() ? "expected POLYGON or MULTIPOLYGON"
                          : "unsupported geometry " + kind + " (expected POLYGON or MULTIPOLYGON)");
    std::string tag = r.word();
    if (tag == "Z" || tag == "M" || tag == "ZM") tag = r.word();
    if (tag == "EMPTY") continue;
    if (!tag.empty()) r.fail("unexpected word " + tag);
    if (kind == "POLYGON") {
      out.push_back(r.polygon());
    } else {
      r.expect('(');
      out.push_back(r.polygon());
      while (r.peek(',')) {
        r.expect(',');
        out.push_back(r.polygon());
      }
      r.expect(')');
    }
  }
  if (out.empty()) throw InputError(name, "no polygon found");
  return out;
}

std::vector<PlanarPolygon> read_planar_wkt(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return parse_planar_wkt(s.str(), path.string());
}

}  // namespace sightline::io
