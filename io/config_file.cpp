#include "io/config_file.hpp"

#include "io/toml_file.hpp"

#include <algorithm>
#include <sstream>

#include "core/error.hpp"

namespace sightline::io {
namespace {

std::string number_text(const toml::node& n) {
  std::ostringstream s;
  s.precision(17);
  if (auto i = n.value<std::int64_t>(); n.is_integer() && i) {
    s << *i;
  } else if (auto d = n.value<double>()) {
    s << *d;
  }
  return s.str();
}

}  // namespace

std::vector<std::string> config_to_arguments(const std::filesystem::path& file,
                                             const std::vector<std::string>& known) {
  const toml::table table = read_toml_file(file, "config file");
  std::vector<std::string> args;
  for (const auto& [key, node] : table) {
    if (!known.empty()) check_toml_key(file, std::string(key.str()), node, known);
    std::string flag = "--" + std::string(key.str());
    for (auto& c : flag) if (c == '_') c = '-';
    if (node.is_boolean()) {
      if (node.value<bool>().value_or(false)) args.push_back(flag);
    } else if (node.is_number()) {
      args.push_back(flag);
      args.push_back(number_text(node));
    } else if (node.is_string()) {
      args.push_back(flag);
      args.push_back(*node.value<std::string>());
    } else if (const auto* arr = node.as_array()) {
      std::string joined;
      for (const auto& item : *arr) {
        if (!item.is_number()) {
          throw InputError(file.string(), "key '" + std::string(key.str()) +
                                              "': arrays may hold numbers only");
        }
        if (!joined.empty()) joined += ",";
        joined += number_text(item);
      }
      args.push_back(flag);
      args.push_back(joined);
    } else {
      throw InputError(file.string(), "key '" + std::string(key.str()) +
                                          "' must be a number, string, boolean or number array");
    }
  }
  return args;
}

}  // namespace sightline::io
