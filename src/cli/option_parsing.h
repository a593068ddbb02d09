#pragma once
/// @file option_parsing.h
/// @brief Strict parsing of option values: the whole text must be a finite number.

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

} // namespace zeta::cli
