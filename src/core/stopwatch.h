#pragma once
/// @file stopwatch.h
/// @brief Wall time of a phase in seconds, as stats and messages report it.

#include <chrono>

namespace zeta {

using Clock = std::chrono::steady_clock;

/// Seconds of wall time since @a t0.
inline double
secondsSince(Clock::time_point t0)
{
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

} // namespace zeta
