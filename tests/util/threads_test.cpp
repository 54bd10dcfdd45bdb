#include "viscache/util/threads.h"

#include <gtest/gtest.h>

namespace viscache {
namespace {

TEST(WorkerThreads, FollowsAGlobalControlLimit) {
    // Reports state the threads that ran: a `--threads 1` limit must show as 1, although the
    // arena still reports every core.
    const int unlimited = workerThreads();
    EXPECT_GE(unlimited, 1);
    {
        tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        EXPECT_EQ(workerThreads(), 1);
    }
    EXPECT_EQ(workerThreads(), unlimited);
}

}  // namespace
}  // namespace viscache
