#include "app/setting.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include "core/error.hpp"

namespace sightline::app {
namespace {

// "1", "0.5", "1e6", "inf": the number; nullopt for anything else (NaN, hexadecimal, spaces).
std::optional<double> read_number(const std::string& text) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return std::nullopt;
  if (text.find_first_of("xX") != std::string::npos) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || std::isnan(v)) return std::nullopt;
  return v;
}

// "12", "+12", "0012": the count; nullopt for anything else or above 2^64-1.
std::optional<std::uint64_t> read_count(const std::string& text) {
  const std::size_t first = !text.empty() && text.front() == '+' ? 1 : 0;
  if (text.size() == first) return std::nullopt;
  std::uint64_t v = 0;
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  for (std::size_t i = first; i < text.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) return std::nullopt;
    const auto d = static_cast<std::uint64_t>(text[i] - '0');
    if (v > (kMax - d) / 10) return std::nullopt;
    v = v * 10 + d;
  }
  return v;
}

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

bool within(double v, const SettingRange& r) {
  if (std::isinf(v)) return v > 0 ? r.max == v && !r.max_open : r.min == v && !r.min_open;
  return (r.min_open ? v > r.min : v >= r.min) && (r.max_open ? v < r.max : v <= r.max);
}

}  // namespace

std::string describe(const SettingRange& r) {
  const bool low = std::isfinite(r.min), high = std::isfinite(r.max) || !r.max_open;
  if (low && high) {
    return std::string("in ") + (r.min_open ? "(" : "[") + number_text(r.min) + ", " +
           number_text(r.max) + (r.max_open ? ")" : "]");
  }
  if (low) return (r.min_open ? "> " : ">= ") + number_text(r.min);
  if (high) return (r.max_open ? "< " : "<= ") + number_text(r.max);
  return "finite";
}

std::string flag_of(const std::string& key) {
  std::string flag = "--" + key;
  for (auto& c : flag) {
    if (c == '_') c = '-';
  }
  return flag;
}

std::function<std::string(const std::string&)> cli_spelling(const CLI::App& app) {
  std::set<std::string> flags;
  const auto collect = [&flags](const CLI::App& a, const auto& self) -> void {
    for (const CLI::Option* o : a.get_options()) {
      for (const auto& l : o->get_lnames()) flags.insert(l);
    }
    for (const CLI::App* sub : a.get_subcommands([](const CLI::App*) { return true; })) {
      self(*sub, self);
    }
  };
  collect(app, collect);
  return [flags = std::move(flags)](const std::string& key) {
    // "camera focal_length_mm": the setting is the first word.
    const std::size_t space = key.find(' ');
    const std::string head = key.substr(0, space);
    const std::string flag = flag_of(head);
    if (flags.count(flag.substr(2)) == 0) return key;
    return space == std::string::npos ? flag : flag + key.substr(space);
  };
}

bool is_count(const SettingSlot& slot) {
  return std::holds_alternative<std::size_t*>(slot) ||
         std::holds_alternative<std::optional<std::size_t>*>(slot);
}

bool is_number(const SettingSlot& slot) {
  return std::holds_alternative<double*>(slot) ||
         std::holds_alternative<std::optional<double>*>(slot);
}

void check_number(const std::string& key, std::string& text, bool count,
                  const std::optional<SettingRange>& range) {
  const SettingRange r = range.value_or(count ? at_least(0) : SettingRange{});
  const std::string allowed = describe(r);
  const auto refuse = [&] {
    throw ParameterError(key, std::string("must be ") + (count ? "an integer" : "a number") +
                                  (allowed == "finite" ? "" : " " + allowed) + " (got '" + text +
                                  "')");
  };
  if (count) {
    const auto v = read_count(text);
    if (!v || !within(static_cast<double>(*v), r)) refuse();
    text = std::to_string(*v);
    return;
  }
  const auto v = read_number(text);
  if (!v || !within(*v, r)) refuse();
}

void check_option(CLI::Option* option, const std::string& key, bool count,
                  const std::optional<SettingRange>& range) {
  const SettingRange r = range.value_or(count ? at_least(0) : SettingRange{});
  // A transform (not a check) so that the count's rewritten text is what CLI11 converts; it
  // runs on the text before any conversion.
  option->transform(CLI::Validator(
      [key, count, range](std::string& text) {
        check_number(key, text, count, range);
        return std::string();
      },
      describe(r)));
}

std::string toml_line(const std::string& key, const SettingSlot& slot, bool numbers) {
  std::ostringstream s;
  s.precision(17);
  s << key << " = ";
  const auto text = [&](const std::string& t) {
    if (!numbers) {
      s << '"' << t << '"';
      return;
    }
    // "a,b,c" -> [a, b, c]; one number stays a number.
    const bool list = t.find(',') != std::string::npos;
    if (list) s << '[';
    for (char c : t) {
      if (c == ',') {
        s << ", ";
      } else {
        s << c;
      }
    }
    if (list) s << ']';
  };
  std::visit(
      [&](auto* v) {
        using T = std::remove_pointer_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) {
          s << (*v ? "true" : "false");
        } else if constexpr (std::is_same_v<T, std::string>) {
          text(*v);
        } else if constexpr (std::is_same_v<T, std::optional<std::string>>) {
          if (*v) text(**v);
        } else if constexpr (std::is_same_v<T, std::optional<double>> ||
                             std::is_same_v<T, std::optional<std::size_t>>) {
          if (*v) s << **v;
        } else {
          s << *v;
        }
      },
      slot);
  s << "\n";
  return s.str();
}

bool recorded(Record rule, const SettingSlot& value, const SettingSlot& fallback) {
  switch (rule) {
    case Record::Never:
      return false;
    case Record::Always:  // an optional slot that is empty has no value to record
    case Record::WhenSet:
      return std::visit(
          [](auto* v) {
            using T = std::remove_pointer_t<decltype(v)>;
            if constexpr (std::is_same_v<T, std::optional<double>> ||
                          std::is_same_v<T, std::optional<std::size_t>> ||
                          std::is_same_v<T, std::optional<std::string>>) {
              return v->has_value();
            } else {
              return true;
            }
          },
          value);
    case Record::WhenChanged:
      return std::visit(
          [&](auto* v) {
            using T = std::remove_pointer_t<decltype(v)>;
            return *v != *std::get<T*>(fallback);
          },
          value);
  }
  return false;
}

}  // namespace sightline::app
