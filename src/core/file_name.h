#pragma once
/// @file file_name.h
/// @brief What a file's name says of its kind.

#include <algorithm>
#include <cctype>
#include <string>

namespace zeta {

/// Whether @a path ends in @a extension (".exr"), ignoring case.
inline bool
hasExtension(const std::string& path, const std::string& extension)
{
    if (path.size() < extension.size()) return false;
    return std::equal(extension.begin(), extension.end(), path.end() - std::ptrdiff_t(extension.size()),
                      [](char a, char b) { return std::tolower(static_cast<unsigned char>(a)) ==
                                                  std::tolower(static_cast<unsigned char>(b)); });
}

} // namespace zeta
