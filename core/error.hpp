#pragma once
// Typed errors. Bad input is an exception that says what is wrong and where; expected outcomes
// (partial coverage, unreachable surface, time limits) are statuses in results, never exceptions.
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>

namespace sightline {

// Root of every error Sightline throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file could not be used: missing, unreadable, unknown format, or its content is invalid.
class InputError : public Error {
 public:
  InputError(std::string file, std::string reason)
      : Error(file + ": " + reason), file_(std::move(file)), reason_(std::move(reason)) {}
  const std::string& file() const { return file_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::string reason_;
};

// Mesh content that cannot be planned on (NaN coordinates, no valid triangle, ...).
// `triangle` is the index in the source order, or npos when the problem is not one triangle's.
class GeometryError : public Error {
 public:
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  explicit GeometryError(const std::string& reason, std::size_t triangle = npos)
      : Error(triangle == npos ? reason : reason + " (triangle " + std::to_string(triangle) + ")"),
        triangle_(triangle) {}
  std::size_t triangle() const { return triangle_; }

 private:
  std::size_t triangle_;
};

// `text` with each `{key}` (a snake_case setting name) written as spell(key); other braces are
// kept as they are, so that a quoted value with braces stays as given. Core's messages and
// warnings name settings this way ("check {scale} or {units}") and never spell a front end's
// syntax; each front end spells them its way (the CLI: `--scale`, Python: `scale`).
inline std::string spell_keys(const std::string& text,
                              const std::function<std::string(const std::string&)>& spell) {
  const auto is_key = [](const std::string& k) {
    if (k.empty()) return false;
    for (const char c : k) {
      if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == ' ')) return false;
    }
    return true;
  };
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const std::size_t close = text[i] == '{' ? text.find('}', i) : std::string::npos;
    if (close == std::string::npos || !is_key(text.substr(i + 1, close - i - 1))) {
      out += text[i];
      continue;
    }
    out += spell(text.substr(i + 1, close - i - 1));
    i = close;
  }
  return out;
}

// A setting (or a library call's argument) out of its valid range. `key` is the setting's name
// as core and the settings table write it (`patch_size`); the reason may name other settings
// as `{key}` ("must be smaller than {max_range}"). Core never spells a front end's syntax:
// what() writes the keys as they are ("invalid min_range: must be smaller than max_range"),
// and message(spell) lets a front end spell them its way (the CLI: `--min-range`).
class ParameterError : public Error {
 public:
  ParameterError(std::string key, std::string reason)
      : Error(compose(key, reason, [](const std::string& k) { return k; })),
        key_(std::move(key)),
        reason_(std::move(reason)) {}
  const std::string& key() const { return key_; }
  // The reason with its `{key}` references.
  const std::string& reason() const { return reason_; }
  // "invalid " + spell(key) + ": " + the reason with each {k} written as spell(k) (k in
  // snake_case; other braces are kept as they are).
  std::string message(const std::function<std::string(const std::string&)>& spell) const {
    return compose(key_, reason_, spell);
  }

 private:
  static std::string compose(const std::string& key, const std::string& reason,
                             const std::function<std::string(const std::string&)>& spell) {
    return "invalid " + spell(key) + ": " + spell_keys(reason, spell);
  }

  std::string key_;
  std::string reason_;
};

// The ray-casting backend reported a failure (Embree error callback, out of memory, ...).
class BackendError : public Error {
 public:
  using Error::Error;
};

}  // namespace sightline
