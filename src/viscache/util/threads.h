#pragma once
// How many threads parallel loops run on, as reports state it.

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>

namespace viscache {

/// Worker threads that TBB's parallel loops use here: the arena's concurrency, lowered by a
/// tbb::global_control limit (`--threads`) where one is active. The arena alone does not
/// see that limit.
inline int workerThreads() {
    const size_t limit =
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
    return int(std::min<size_t>(size_t(tbb::this_task_arena::max_concurrency()), limit));
}

}  // namespace viscache
