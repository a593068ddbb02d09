#pragma once
/// @file input_error.h
/// @brief The message a refusal gives, for tests that compare it.

#include "zeta/error.h"

#include <string>

namespace zeta::test {

/// The message of the InputError @a f throws; "" if it returns.
template <typename F>
std::string
inputErrorOf(F&& f)
{
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

} // namespace zeta::test
