#pragma once
// A table of settings, one row each: the key, where the value lives, the help, the range or the
// choices, and when a plan's config.toml records it. Every front end derives from the rows: the
// CLI flag is `--` and the key with dashes (`patch_size` -> `--patch-size`), the TOML key and
// the Python keyword are the key itself; out-of-range values are refused before any work with a
// ParameterError naming the flag and the allowed range. A value's type is its slot's type.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace sightline::app {

// Where a setting's value lives. Options hold the value as given, optional ones nullopt when
// not given; text values are parsed by the stage that reads them.
using SettingSlot =
    std::variant<bool*, double*, std::optional<double>*, std::size_t*,
                 std::optional<std::size_t>*, std::string*, std::optional<std::string>*>;
// Seeds are std::uint64_t: the same slot as counts here.
static_assert(std::is_same_v<std::size_t, std::uint64_t>);

// Numeric range of a number or count setting. Bounds are closed unless marked open; an
// infinite closed bound admits "inf".
struct SettingRange {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double min = -kInf;
  double max = kInf;
  bool min_open = false;
  bool max_open = true;
};
inline SettingRange at_least(double min) { return {min, SettingRange::kInf, false, true}; }
inline SettingRange above(double min) { return {min, SettingRange::kInf, true, true}; }
inline SettingRange between(double min, double max, bool min_open = false) {
  return {min, max, min_open, false};
}

// When config.toml records a setting: never, always, when the value is set (optional slots),
// when it differs from the default.
enum class Record { Never, Always, WhenSet, WhenChanged };

template <class Values>
struct Setting {
  std::string key{};                           // core's name: patch_size
  std::function<SettingSlot(Values&)> slot{};  // the value
  std::string help{};
  std::optional<SettingRange> range{};  // numbers and counts; nullopt: any finite number
  std::vector<std::string> choices{};   // text: the allowed values (empty: any)
  bool numbers = false;                 // text of comma-separated numbers (a TOML array)
  std::string excludes{};               // the key of a setting that cannot be given with it
  Record mesh = Record::Never;        // config.toml of a mesh plan
  Record floor = Record::Never;       // config.toml of a floor-plan plan
  // config.toml: records the setting only when this also holds for the values (nullptr: no
  // further condition), e.g. the greedy pool only for greedy plans.
  bool (*record_if)(const Values&) = nullptr;
};

// The slot of a data member, for a row.
template <class Values, class T>
std::function<SettingSlot(Values&)> member(T Values::*m) {
  return [m](Values& v) -> SettingSlot { return &(v.*m); };
}

// "patch_size" -> "--patch-size".
std::string flag_of(const std::string& key);

// The rows of `Inner` as rows of `Outer`, whose `member` holds an Inner.
template <class Outer, class Inner>
std::vector<Setting<Outer>> nested(std::vector<Setting<Inner>> rows, Inner Outer::*member) {
  std::vector<Setting<Outer>> out;
  for (auto& r : rows) {
    auto inner = std::move(r.slot);
    out.push_back({std::move(r.key),
                   [inner, member](Outer& o) { return inner(o.*member); },
                   std::move(r.help), r.range, std::move(r.choices), r.numbers,
                   std::move(r.excludes), r.mesh, r.floor, nullptr});
  }
  return out;
}

// Registers each row on `sub` (flags for bool slots, options otherwise), bound to `values`,
// with its range check (a ParameterError naming the flag, thrown while parsing) and choices.
// Returns the options in row order.
template <class Values>
std::vector<CLI::Option*> add_settings(CLI::App& sub, const std::vector<Setting<Values>>& rows,
                                       Values& values);

// Throws ParameterError(flag_of(key), ...) unless `text` is a number (`integer`: decimal
// digits) within `range`; an integer's leading zeros are dropped from `text`.
void check_number(const std::string& key, std::string& text, bool integer,
                  const std::optional<SettingRange>& range);

// The TOML line `key = value` for a row's value (numbers with 17 digits, text quoted, lists of
// numbers as arrays, a one-number list as the number).
std::string toml_line(const std::string& key, const SettingSlot& slot, bool numbers);

// Whether config.toml records a row's value, by its rule for the input kind: `value` and
// `fallback` are the row's slots in the values used and in the defaults.
bool recorded(Record rule, const SettingSlot& value, const SettingSlot& fallback);

// --- implementation of the template ---

template <class Values>
std::vector<CLI::Option*> add_settings(CLI::App& sub, const std::vector<Setting<Values>>& rows,
                                       Values& values) {
  std::vector<CLI::Option*> out;
  for (const auto& r : rows) {
    const std::string flag = flag_of(r.key);
    CLI::Option* o = std::visit(
        [&](auto* v) -> CLI::Option* {
          using T = std::remove_pointer_t<decltype(v)>;
          if constexpr (std::is_same_v<T, bool>) {
            return sub.add_flag(flag, *v, r.help);
          } else {
            return sub.add_option(flag, *v, r.help);
          }
        },
        r.slot(values));
    const bool integer = std::visit(
        [](auto* v) {
          using T = std::remove_pointer_t<decltype(v)>;
          return std::is_same_v<T, std::size_t> || std::is_same_v<T, std::optional<std::size_t>>;
        },
        r.slot(values));
    const bool number = std::visit(
        [](auto* v) {
          using T = std::remove_pointer_t<decltype(v)>;
          return !std::is_same_v<T, bool> && !std::is_same_v<T, std::string> &&
                 !std::is_same_v<T, std::optional<std::string>>;
        },
        r.slot(values));
    if (number) {
      // Checked before CLI11 converts: it would read "-1" as a huge count.
      const std::string key = r.key;
      const auto range = r.range;
      o->check(CLI::Validator(
          [key, integer, range](std::string& text) {
            check_number(key, text, integer, range);
            return std::string();
          },
          ""));
    }
    if (!r.choices.empty()) o->check(CLI::IsMember(r.choices));
    out.push_back(o);
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].excludes.empty()) continue;
    for (std::size_t j = 0; j < rows.size(); ++j) {
      if (rows[j].key == rows[i].excludes) out[i]->excludes(out[j]);
    }
  }
  return out;
}

}  // namespace sightline::app
