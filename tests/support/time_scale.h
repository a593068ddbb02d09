#pragma once
/// @file time_scale.h
/// @brief How much longer the tests' time bounds are in this build.

namespace zeta::test {

/// @brief 1, or more under the sanitizers (ZETA_TIME_SCALE, set by CMake), whose checks slow
/// every instruction down: a bound scaled so still catches a hang or a cancel that never
/// comes, and not a sanitizer's overhead.
#ifdef ZETA_TIME_SCALE
constexpr int kTimeScale = ZETA_TIME_SCALE;
#else
constexpr int kTimeScale = 1;
#endif

} // namespace zeta::test
