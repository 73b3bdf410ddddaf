#pragma once
// A table of settings, one row each: the key (core's name, `patch_size`), where the value lives
// (its type is the slot's type), the help, the range or the choices, and when a plan's
// config.toml records it. Every front end derives from the rows: the CLI flag is `--` and the
// key with dashes (`--patch-size`); the TOML key and the Python keyword are the key itself. A
// number outside its range is refused while the arguments are parsed, before CLI11 converts
// it, with a ParameterError naming the setting and the allowed range; counts take decimal digits
// only (CLI11 alone reads "-1" as 2^64-1 and "010" as octal).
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

// Where a setting's value lives. Optional slots are nullopt when not given; text values are
// parsed by the stage that reads them (lists of numbers by parse_numbers).
using SettingSlot =
    std::variant<bool*, double*, std::optional<double>*, std::size_t*, std::optional<std::size_t>*,
                 std::string*, std::optional<std::string>*>;
// Seeds are std::uint64_t: the same slot as counts here.
static_assert(std::is_same_v<std::size_t, std::uint64_t>);

// The allowed values of a number or count. Bounds are closed unless marked open; infinite
// values are refused unless a bound is closed at infinity (an unlimited range: "inf"). A count
// has no fractional part and at most 2^64-1.
struct SettingRange {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double min = -kInf;
  double max = kInf;
  bool min_open = true;
  bool max_open = true;
};
// [min, inf): a finite number or count of at least `min`.
inline SettingRange at_least(double min) {
  return {min, SettingRange::kInf, false, true};
}
// (min, inf): finite and above `min`.
inline SettingRange above(double min) {
  return {min, SettingRange::kInf, true, true};
}
// [min, max], or (min, max] with `min_open`.
inline SettingRange between(double min, double max, bool min_open = false) {
  return {min, max, min_open, false};
}

// The range as a message reads it: "in (0, 1]", ">= 1", "> 0", "in (0, inf]", "finite".
std::string describe(const SettingRange& range);

// When config.toml records a setting: never, always (an optional slot: when set), when the value
// is set (optional slots), when it differs from the default.
enum class Record { Never, Always, WhenSet, WhenChanged };

template <class Values>
struct Setting {
  std::string key{};                           // core's name: patch_size
  std::function<SettingSlot(Values&)> slot{};  // the value
  std::string help{};
  // Numbers and counts; nullopt: any finite number (any count).
  std::optional<SettingRange> range{};
  std::vector<std::string> choices{};  // text: the allowed values (empty: any)
  bool numbers = false;                // text of comma-separated numbers (a TOML array)
  std::string excludes{};              // the key of a setting that cannot be given with it
  Record mesh = Record::Never;         // config.toml of a mesh plan
  Record floor = Record::Never;        // config.toml of a floor-plan plan
  // config.toml: records the setting only when this also holds for the values recorded
  // (nullptr: no further condition), e.g. the greedy pool only for greedy plans.
  bool (*record_if)(const Values&) = nullptr;
};

// The slot of a data member, for a row.
template <class Values, class T>
std::function<SettingSlot(Values&)> member(T Values::*m) {
  return [m](Values& v) -> SettingSlot { return &(v.*m); };
}

// A row's slot in const values (the rows only read through it).
template <class Values>
SettingSlot slot_of(const Setting<Values>& row, const Values& values) {
  return row.slot(const_cast<Values&>(values));
}

// "patch_size" -> "--patch-size".
std::string flag_of(const std::string& key);

// The rows of `Inner` as rows of `Outer`, whose `member` holds an Inner.
template <class Outer, class Inner>
std::vector<Setting<Outer>> nested(const std::vector<Setting<Inner>>& rows, Inner Outer::*member) {
  std::vector<Setting<Outer>> out;
  for (const auto& r : rows) {
    auto inner = r.slot;
    out.push_back({r.key, [inner, member](Outer& o) { return inner(o.*member); }, r.help, r.range,
                   r.choices, r.numbers, r.excludes, r.mesh, r.floor, nullptr});
  }
  return out;
}

// How the CLI spells a ParameterError's keys (ParameterError::message): a key that is a long
// option of `app` or of one of its sub-commands as its flag (`patch_size` -> `--patch-size`),
// any other key (a library argument) as it is.
std::function<std::string(const std::string&)> cli_spelling(const CLI::App& app);

// Whether a slot holds a count (an unsigned integer) or a number (a double).
bool is_count(const SettingSlot& slot);
bool is_number(const SettingSlot& slot);

// Throws ParameterError(key, ...) unless `text` is a number within `range` (`count`:
// decimal digits, an optional '+', at most 2^64-1). A count's text is rewritten as its decimal
// value (leading zeros dropped, so that it is not read as octal).
void check_number(const std::string& key, std::string& text, bool count,
                  const std::optional<SettingRange>& range);

// Adds the range check of a number or count option that is not a row (e.g. `audit --points`).
void check_option(CLI::Option* option, const std::string& key, bool count,
                  const std::optional<SettingRange>& range);

// Registers each row on `sub` (flags for bool slots, options otherwise), bound to `values`,
// with its range check and choices. Returns the options in row order.
template <class Values>
std::vector<CLI::Option*> add_settings(CLI::App& sub, const std::vector<Setting<Values>>& rows,
                                       Values& values);

// The TOML line `key = value\n` for a row's value (numbers with 17 digits, text quoted, lists
// of numbers as arrays, a one-number list as the number).
std::string toml_line(const std::string& key, const SettingSlot& slot, bool numbers);

// Whether config.toml records a row's value, by its rule for the input kind: `value` and
// `fallback` are the row's slots in the values recorded and in the defaults.
bool recorded(Record rule, const SettingSlot& value, const SettingSlot& fallback);

// --- implementation of the template ---

template <class Values>
std::vector<CLI::Option*> add_settings(CLI::App& sub, const std::vector<Setting<Values>>& rows,
                                       Values& values) {
  std::vector<CLI::Option*> out;
  for (const auto& r : rows) {
    const std::string flag = flag_of(r.key);
    const SettingSlot slot = r.slot(values);
    CLI::Option* o = std::visit(
        [&](auto* v) -> CLI::Option* {
          using T = std::remove_pointer_t<decltype(v)>;
          if constexpr (std::is_same_v<T, bool>) {
            return sub.add_flag(flag, *v, r.help);
          } else {
            return sub.add_option(flag, *v, r.help);
          }
        },
        slot);
    if (is_number(slot) || is_count(slot)) check_option(o, r.key, is_count(slot), r.range);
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
