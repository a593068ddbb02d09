#pragma once
/// @file arena.h
/// @brief The one task arena a render runs in, setup included, for either model.

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <utility>

namespace zeta {

/// @brief The threads a render asking for @a requested (0: all cores) runs on: at most the
/// parallelism TBB allows (the cores, unless a tbb::global_control raised it). Why clamp: TBB
/// runs no more workers than that anyway, and says so on stderr in its own words when an
/// arena asks for more; RenderStats::threads tells the truth.
inline int
renderThreads(int requested)
{
    const int allowed = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    return requested > 0 ? std::min(requested, allowed) : tbb::this_task_arena::max_concurrency();
}

/// @brief @a body(threads) run inside a task arena of renderThreads(@a requested) threads.
/// @details Why setup inside the arena too: its parallel loops (bricks, mask dilation, dense
/// copies) would otherwise take every core whatever the thread count says.
template <typename BodyT>
auto
runInArena(int requested, BodyT&& body)
{
    const int threads = renderThreads(requested);
    tbb::task_arena arena(threads);
    return arena.execute([&] { return body(threads); });
}

} // namespace zeta
