#include "io/toml_file.hpp"

#include <algorithm>
#include <sstream>

#include "core/error.hpp"
#include "io/did_you_mean.hpp"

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

void check_toml_key(const std::filesystem::path& file, const std::string& key,
                    const toml::node& node, const std::vector<std::string>& known) {
  std::string name = key;
  std::replace(name.begin(), name.end(), '-', '_');
  if (std::find(known.begin(), known.end(), name) != known.end()) return;
  throw InputError(file.string(), "line " + std::to_string(node.source().begin.line) + ": " +
                                      unknown_name_reason("key", key, known));
}

}  // namespace sightline::io
