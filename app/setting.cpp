#include "app/setting.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/error.hpp"

namespace sightline::app {
namespace {

// "1", "0.5", "1e6": the number; "inf" and "infinity" (either sign); nullopt otherwise.
std::optional<double> read_number(const std::string& text) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || std::isnan(v)) return std::nullopt;
  // Hexadecimal floats are no one's settings.
  if (text.find_first_of("xX") != std::string::npos && std::isfinite(v)) return std::nullopt;
  return v;
}

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string range_text(const SettingRange& r) {
  const bool low = std::isfinite(r.min), high = std::isfinite(r.max);
  if (low && high) {
    return std::string("in ") + (r.min_open ? "(" : "[") + number_text(r.min) + ", " +
           number_text(r.max) + (r.max_open ? ")" : "]");
  }
  if (low) return (r.min_open ? "> " : ">= ") + number_text(r.min);
  if (high) return (r.max_open ? "< " : "<= ") + number_text(r.max);
  return "finite";
}

}  // namespace

std::string flag_of(const std::string& key) {
  std::string flag = "--" + key;
  for (auto& c : flag) {
    if (c == '_') c = '-';
  }
  return flag;
}

void check_number(const std::string& key, std::string& text, bool integer,
                  const std::optional<SettingRange>& range) {
  const SettingRange r = range.value_or(SettingRange{});
  const std::string allowed = range_text(r);
  const auto refuse = [&] {
    throw ParameterError(flag_of(key), std::string("must be ") +
                                           (integer ? "an integer" : "a number") +
                                           (allowed == "finite" ? "" : " " + allowed) +
                                           " (got '" + text + "')");
  };
  if (integer) {
    // Decimal digits only (a sign is read so that "-1" is refused by its range, not wrapped
    // round to a huge count); leading zeros dropped so the value is not read as octal.
    const std::size_t sign = !text.empty() && text.front() == '-' ? 1 : 0;
    if (text.size() == sign || text.find_first_not_of("0123456789", sign) != std::string::npos) {
      refuse();
    }
  }
  const auto v = read_number(text);
  if (!v) refuse();
  if (std::isinf(*v)) {
    const bool bound = *v > 0 ? std::isinf(r.max) && !r.max_open : std::isinf(r.min) && !r.min_open;
    if (!bound) refuse();
    return;
  }
  if (r.min_open ? !(*v > r.min) : !(*v >= r.min)) refuse();
  if (r.max_open ? !(*v < r.max) : !(*v <= r.max)) refuse();
  if (integer) {
    const std::size_t first = text.find_first_not_of('0');
    text = first == std::string::npos ? "0" : text.substr(first);
    if (text.size() > 20 || (text.size() == 20 && text > "18446744073709551615")) refuse();
  }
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
    case Record::Never: return false;
    case Record::Always: return true;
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
