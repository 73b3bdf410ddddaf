#include "io/toml_file.hpp"

#include <sstream>

#include "core/error.hpp"

namespace sightline::io {

toml::table read_toml_file(const std::filesystem::path& file, const std::string& what) {
  if (!std::filesystem::is_regular_file(file)) throw InputError(file.string(), what + " not found");
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    std::ostringstream where;
    where << "TOML syntax error at line " << e.source().begin.line << ", column "
          << e.source().begin.column << ": " << e.description();
    throw InputError(file.string(), where.str());
  }
}

}  // namespace sightline::io
