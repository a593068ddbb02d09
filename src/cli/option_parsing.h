#pragma once
/// @file option_parsing.h
/// @brief Strict parsing of option values: the whole text must be a finite number.

#include "zeta/options.h"

#include <openvdb/openvdb.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace zeta::cli {

/// @brief A finite double; @a option names the option in the InputError message.
double parseNumber(const std::string& option, const std::string& text);
/// @brief An int within [lo, hi].
int parseInt(const std::string& option, const std::string& text, int lo, int hi);
/// @brief A non-negative 64-bit integer (seeds).
std::uint64_t parseUint64(const std::string& option, const std::string& text);
/// @brief "X,Y,Z": three finite numbers.
openvdb::Vec3d parseVec3(const std::string& option, const std::string& text);
/// @brief "WxH" with both sides positive.
std::pair<int, int> parseResolution(const std::string& option, const std::string& text);
/// @brief "A,B,...": one or more finite numbers.
std::vector<double> parseNumberList(const std::string& option, const std::string& text);

/// @a v as --help shows a default: ostream's shortest form ("0.125", "1e-06").
std::string formatNumber(double v);

/// --help's text of a choice (zeta/options.h): "riemann (default): g = L(1 - zeta); max: ...".
template <typename E>
std::string
choiceHelp(E defaultValue)
{
    std::string text;
    for (const auto& c : Choices<E>::entries) {
        if (!text.empty()) text += "; ";
        text.append(c.name).append(c.value == defaultValue && c.name == nameOf(c.value) ? " (default)" : "");
        text.append(": ").append(c.help);
    }
    return text;
}

/// --help's value type of a choice: "riemann|max|linear|exact".
template <typename E>
std::string
choiceType()
{
    std::string text;
    for (const auto& c : Choices<E>::entries) text.append(text.empty() ? "" : "|").append(c.name);
    return text;
}

} // namespace zeta::cli
