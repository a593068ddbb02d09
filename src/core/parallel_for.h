#pragma once
/// @file parallel_for.h
/// @brief tbb::parallel_for, with the ordering it guarantees made visible to ThreadSanitizer.

#include <tbb/parallel_for.h>

#if defined(__SANITIZE_THREAD__)
#define ZETA_THREAD_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define ZETA_THREAD_SANITIZER 1
#endif
#endif

#ifdef ZETA_THREAD_SANITIZER
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

namespace zeta {

/// @brief tbb::parallel_for(@a range, @a body); under ThreadSanitizer, also the edges of its
/// fork and join.
/// @details Why the edges: Debian's TBB is not built with TSan, so the hand-over of a task
/// to a worker thread and back happens where TSan cannot see it, and every write made before
/// the loop and read by a body (or made by a body and read after the loop) is reported as a
/// race. The edges added are exactly those parallel_for guarantees: what comes before the
/// loop happens before every body, and every body before what comes after. Bodies stay
/// unordered among themselves (they acquire one address and release another), so a race
/// between two of them is still reported.
template <typename Range, typename Body>
void
parallelFor(const Range& range, const Body& body)
{
#ifdef ZETA_THREAD_SANITIZER
    char fork = 0, join = 0;
    __tsan_release(&fork);
    tbb::parallel_for(range, [&](const Range& part) {
        __tsan_acquire(&fork);
        body(part);
        __tsan_release(&join);
    });
    __tsan_acquire(&join);
#else
    tbb::parallel_for(range, body);
#endif
}

} // namespace zeta
