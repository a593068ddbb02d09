#pragma once
/// @file thread_sanitizer.h
/// @brief ZETA_THREAD_SANITIZER: defined in a ThreadSanitizer build, by GCC or by Clang.

#if defined(__SANITIZE_THREAD__)
#define ZETA_THREAD_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define ZETA_THREAD_SANITIZER 1
#endif
#endif
