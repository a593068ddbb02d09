#pragma once
/// @file error.h
/// @brief The one exception type zeta throws for problems with its input.

#include <stdexcept>
#include <string>

namespace zeta {

/// @brief Bad input: a file, grid, option or voxel the renderer refuses.
/// @details The message is one line and names the offending file, grid or option.
/// The CLI catches it once, prints it and exits with code 2, writing nothing.
class InputError : public std::runtime_error {
public:
    explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

} // namespace zeta
