// simdTarget: a function compiled once per Highway target, called through the same dynamic
// dispatch as the kernels, reports the target it was compiled for.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "viscache/util/simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace viscache {
namespace HWY_NAMESPACE {

int64_t CompiledTarget() { return HWY_TARGET; }

}  // namespace HWY_NAMESPACE
}  // namespace viscache
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "viscache/util/simd.h"

namespace viscache {

HWY_EXPORT(CompiledTarget);

std::string simdTarget() { return hwy::TargetName(HWY_DYNAMIC_DISPATCH(CompiledTarget)()); }

}  // namespace viscache
#endif
