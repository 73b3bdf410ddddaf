#include "keywords.hpp"

#include <pybind11/stl.h>

#include <algorithm>
#include <cctype>

#include "core/error.hpp"
#include "errors.hpp"
#include "io/config_file.hpp"

namespace sightline::python {
namespace {

// The long option `app` registers for `keyword`, or nullptr.
const CLI::Option* option_of(const CLI::App& app, const std::string& keyword) {
  for (const CLI::Option* o : app.get_options()) {
    for (const auto& l : o->get_lnames()) {
      if (keyword_of(l) == keyword) return o;
    }
  }
  return nullptr;
}

std::string number_text(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) throw py::type_error("a bool where a number is expected");
  // Integers (numpy's too) as integers, so count options read them.
  if (py::hasattr(v, "__index__")) return py::str(py::module_::import("operator").attr("index")(v));
  // repr of a float is the shortest text that reads back to the same double.
  return py::repr(py::float_(py::reinterpret_borrow<py::object>(v)));
}

// One value as a flag's text; TypeError for anything else.
std::string value_text(const std::string& keyword, const py::handle& v) {
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::hasattr(v, "__fspath__")) return py::str(py::module_::import("os").attr("fspath")(v));
  if (py::hasattr(v, "__index__") || (py::hasattr(v, "__float__") && !py::hasattr(v, "__len__"))) {
    return number_text(v);
  }
  if (py::hasattr(v, "__iter__")) {
    std::vector<std::string> items;
    for (const py::handle item : v) {
      items.push_back(py::isinstance<py::str>(item) ? item.cast<std::string>() : number_text(item));
    }
    std::string out;
    const char* sep = keyword == "size" ? "x" : ",";
    for (std::size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
    return out;
  }
  throw py::type_error(keyword + ": expected a number, a string or a sequence of numbers, got " +
                       std::string(py::str(py::type::handle_of(v).attr("__name__"))));
}

}  // namespace

std::string keyword_of(std::string_view flag) {
  while (!flag.empty() && flag.front() == '-') flag.remove_prefix(1);
  std::string out(flag);
  std::replace(out.begin(), out.end(), '-', '_');
  return out;
}

std::string with_keywords(const std::string& message) {
  std::string out;
  for (std::size_t i = 0; i < message.size();) {
    const bool flag = message.compare(i, 2, "--") == 0 && i + 2 < message.size() &&
                      std::islower(static_cast<unsigned char>(message[i + 2])) &&
                      (i == 0 || !std::isalnum(static_cast<unsigned char>(message[i - 1])));
    if (!flag) {
      out += message[i++];
      continue;
    }
    std::size_t j = i + 2;
    while (j < message.size() &&
           (std::isalnum(static_cast<unsigned char>(message[j])) || message[j] == '-')) {
      ++j;
    }
    out += keyword_of(message.substr(i, j - i));
    i = j;
  }
  return out;
}

std::vector<std::string> keywords_of(const CLI::App& app) {
  std::vector<std::string> out;
  for (const CLI::Option* o : app.get_options()) {
    if (!o->get_lnames().empty() && o->get_lnames().front() != "help") {
      out.push_back(keyword_of(o->get_lnames().front()));
    }
  }
  return out;
}

std::vector<std::string> to_arguments(const CLI::App& app, const py::dict& kwargs,
                                      const char* function) {
  std::vector<std::string> args;
  for (const auto& [key, value] : kwargs) {
    const std::string keyword = py::str(key);
    const CLI::Option* o = option_of(app, keyword);
    if (!o) {
      throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" +
                           keyword + "'");
    }
    if (value.is_none()) continue;
    const std::string flag = "--" + o->get_lnames().front();
    if (keyword == "config") {
      std::vector<std::string> known = keywords_of(app);
      known.erase(std::remove(known.begin(), known.end(), "config"), known.end());
      const auto extra = io::config_to_arguments(value_text(keyword, value), known);
      args.insert(args.begin(), extra.begin(), extra.end());
      continue;
    }
    if (o->get_expected_max() == 0) {  // a flag: True gives it, False leaves it out
      if (!py::isinstance<py::bool_>(value)) throw py::type_error(keyword + ": expected a bool");
      if (value.cast<bool>()) args.push_back(flag);
      continue;
    }
    if (py::isinstance<py::bool_>(value)) {
      throw py::type_error(keyword + ": expected a value, not a bool");
    }
    // `=` keeps values that start with '-' (negative coordinates) attached to their flag.
    args.push_back(flag + "=" + value_text(keyword, value));
  }
  return args;
}

void parse_arguments(CLI::App& app, std::vector<std::string> args) {
  std::reverse(args.begin(), args.end());  // CLI11's vector form takes them last first
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    // CLI11's own text (as the CLI prints it); the keyword is the first flag it names.
    const std::string text = e.what();
    const auto at = text.find("--");
    std::string keyword;
    if (at != std::string::npos) {
      auto end = text.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-", at + 2);
      keyword = keyword_of(text.substr(at, end == std::string::npos ? end : end - at));
    }
    throw_parameter_error(keyword, with_keywords(text));
  }
}

}  // namespace sightline::python
