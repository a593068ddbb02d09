#pragma once
/// @file parse_errors.h
/// @brief CLI11's parse errors in zeta's words: an unknown option or command named with the
/// nearest one the command has ("did you mean --step?"), and the command's own help.

#include <CLI/CLI.hpp>

#include <string>

namespace zeta::cli {

/// @brief The one line `zeta` prints for @a error, which CLI11 raised parsing @a argv with
/// @a app: "unknown option --stpe (did you mean --step?); see zeta render --help".
std::string explainParseError(const CLI::App& app, const CLI::ParseError& error, int argc, const char* const* argv);

/// @brief The one line for an option of @a app (or of the subcommand it ran) given an empty
/// value (`--simd ""`), which zeta would otherwise read as the option not given; "" if none.
std::string emptyValueError(const CLI::App& app);

/// Levenshtein distance between @a a and @a b (insertions, deletions, substitutions).
std::size_t editDistance(const std::string& a, const std::string& b);

} // namespace zeta::cli
