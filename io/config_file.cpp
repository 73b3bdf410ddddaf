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

// Edits (insert, delete, substitute) that turn `a` into `b`.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// Throws unless `key` is one of `known` (none given: any key).
void check_key(const std::filesystem::path& file, const std::string& key, const toml::node& node,
               const std::vector<std::string>& known) {
  if (known.empty()) return;
  std::string name = key;
  std::replace(name.begin(), name.end(), '-', '_');
  if (std::find(known.begin(), known.end(), name) != known.end()) return;
  std::string reason =
      "line " + std::to_string(node.source().begin.line) + ": unknown key '" + key + "'";
  const std::string* nearest = nullptr;
  std::size_t best = 0;
  for (const auto& k : known) {
    const std::size_t d = edit_distance(name, k);
    if (!nearest || d < best) nearest = &k, best = d;
  }
  // A suggestion only when it is close: at most a third of the key's letters differ.
  if (nearest && best <= std::max<std::size_t>(1, name.size() / 3)) {
    reason += " (did you mean '" + *nearest + "'?)";
  }
  throw InputError(file.string(), reason);
}

}  // namespace

std::vector<std::string> config_to_arguments(const std::filesystem::path& file,
                                             const std::vector<std::string>& known) {
  const toml::table table = read_toml_file(file, "config file");
  std::vector<std::string> args;
  for (const auto& [key, node] : table) {
    check_key(file, std::string(key.str()), node, known);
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
