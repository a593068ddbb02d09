#pragma once
/// @file parallel_for.h
/// @brief tbb::parallel_for, with the ordering it guarantees made visible to ThreadSanitizer.

#include "core/thread_sanitizer.h"

#include <tbb/parallel_for.h>

#ifdef ZETA_THREAD_SANITIZER
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);

namespace zeta::detail {

/// @brief The body TBB copies into its tasks, telling TSan that each copy is made before it is
/// read or run.
/// @details Why: TBB builds a task (and copies this body into it) on one thread and may run it
/// on another, handing it over inside libtbb where TSan cannot see. So every copy releases its
/// own address once its members are written, and whoever reads a copy (to run it, or to copy it
/// into a child task when the range splits) first acquires that address. The members are
/// assigned in the constructor's body, after the acquire, never in its initializer list.
template <typename Range, typename Body>
class TaskEdgeBody
{
public:
    TaskEdgeBody(const Body& body, char& fork, char& join)
        : mBody(&body), mFork(&fork), mJoin(&join)
    {
        __tsan_release(this);
    }

    TaskEdgeBody(const TaskEdgeBody& other)
    {
        __tsan_acquire(const_cast<TaskEdgeBody*>(&other));
        mBody = other.mBody;
        mFork = other.mFork;
        mJoin = other.mJoin;
        __tsan_release(this);
    }

    TaskEdgeBody& operator=(const TaskEdgeBody&) = delete;

    void operator()(const Range& part) const
    {
        __tsan_acquire(const_cast<TaskEdgeBody*>(this));
        __tsan_acquire(mFork);
        (*mBody)(part);
        __tsan_release(mJoin);
    }

private:
    const Body* mBody = nullptr;
    char* mFork = nullptr;
    char* mJoin = nullptr;
};

} // namespace zeta::detail
#endif

namespace zeta {

/// @brief tbb::parallel_for(@a range, @a body); under ThreadSanitizer, also the edges of its
/// fork and join.
/// @details Why the edges: Debian's TBB is not built with TSan, so the hand-over of a task
/// to a worker thread and back happens where TSan cannot see it, and every write made before
/// the loop and read by a body (or made by a body and read after the loop) is reported as a
/// race. The edges added are exactly those parallel_for guarantees: what comes before the
/// loop happens before every body, and every body before what comes after; a task's copy of
/// the body is made before the task runs (detail::TaskEdgeBody). Bodies stay unordered among
/// themselves (they acquire one address and release another), so a race between two of them
/// is still reported.
template <typename Range, typename Body>
void
parallelFor(const Range& range, const Body& body)
{
#ifdef ZETA_THREAD_SANITIZER
    char fork = 0, join = 0;
    __tsan_release(&fork);
    tbb::parallel_for(range, detail::TaskEdgeBody<Range, Body>(body, fork, join));
    __tsan_acquire(&join);
#else
    tbb::parallel_for(range, body);
#endif
}

} // namespace zeta
