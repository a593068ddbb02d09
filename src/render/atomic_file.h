#pragma once
/// @file atomic_file.h
/// @brief Writing an output file so that it either appears whole or not at all.

#include <functional>
#include <string>

namespace zeta {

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
