#pragma once
/// @file files.h
/// @brief Output files: what a name says of a file's kind, and writing a file so that it
/// either appears whole or not at all.

#include <algorithm>
#include <cctype>
#include <functional>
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

/// @brief Throws InputError if @a path cannot be an output file: its folder is missing or
/// not writable, or the path is a folder. Called before rendering, so nothing is wasted.
void checkWritable(const std::string& path);

/// @brief Call @a write with a temporary path in the folder of @a path, flush the result
/// to disk and rename it over @a path. If @a write throws, the temporary file is removed
/// and the exception propagates: no partial file is ever left under @a path.
void writeAtomically(const std::string& path, const std::function<void(const std::string& tmpPath)>& write);

/// @brief The temporary file a writeAtomically() is writing now, or null: for a signal
/// handler that ends the process to unlink (async-signal-safe; the path stays valid).
const char* temporaryFileInProgress();

} // namespace zeta
