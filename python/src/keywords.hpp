#pragma once
// Python keywords <-> the CLI's flags. A function's keywords are the flags of the matching
// command (`max_range=` is `--max-range`); values are turned into the flag's text and parsed
// by the same CLI11 definitions, so the checks and their messages are the CLI's, with each flag
// written as its keyword.
#include <pybind11/pybind11.h>

#include <CLI/CLI.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace sightline::python {

namespace py = pybind11;

// "--max-range" -> "max_range".
std::string keyword_of(std::string_view flag);

// `message` with every "--flag-name" written as its keyword.
std::string with_keywords(const std::string& message);

// The keywords `app` accepts (its long options), in registration order.
std::vector<std::string> keywords_of(const CLI::App& app);

// Command-line arguments for `kwargs`: None is left out; True is the bare flag and False leaves
// a flag out; numbers are written exactly (repr); sequences are comma-joined ("size" as WxH);
// str and os.PathLike as they are. A `config` keyword is expanded first (io/config_file.hpp) so
// the other keywords win, as on the command line. TypeError for a keyword `app` does not have
// (naming `function`) or a value of no usable type.
std::vector<std::string> to_arguments(const CLI::App& app, const py::dict& kwargs,
                                      const char* function);

// Parses `args` (in command-line order) into `app`'s bound variables. A CLI11 error becomes
// sightline.ParameterError (a ValueError) naming the keyword.
void parse_arguments(CLI::App& app, std::vector<std::string> args);

}  // namespace sightline::python
