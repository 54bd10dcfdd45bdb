#pragma once
// Running a test body on every SIMD target: a test of a kernel with runtime dispatch would
// otherwise run only the CPU's best one.

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <cstdint>

namespace viscache::test {

/// Runs `body` on every Highway target this build has and the CPU supports, then restores
/// the normal choice.
template <typename F>
void onEveryTarget(F&& body) {
    for (const int64_t target : hwy::SupportedAndGeneratedTargets()) {
        hwy::SetSupportedTargetsForTest(target);
        SCOPED_TRACE(hwy::TargetName(target));
        body();
    }
    hwy::SetSupportedTargetsForTest(0);
}

}  // namespace viscache::test
