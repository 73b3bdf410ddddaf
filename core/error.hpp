#pragma once
// Typed errors. Bad input is an exception that says what is wrong and where; expected outcomes
// (partial coverage, unreachable surface, time limits) are statuses in results, never exceptions.
#include <cstddef>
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

// A parameter out of its valid range; carries the parameter's user-facing name.
class ParameterError : public Error {
 public:
  ParameterError(std::string parameter, const std::string& reason)
      : Error("invalid " + parameter + ": " + reason), parameter_(std::move(parameter)) {}
  const std::string& parameter() const { return parameter_; }

 private:
  std::string parameter_;
};

// The ray-casting backend reported a failure (Embree error callback, out of memory, ...).
class BackendError : public Error {
 public:
  using Error::Error;
};

}  // namespace sightline
