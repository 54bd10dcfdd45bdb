#pragma once
// Four float lanes and their comparison masks (GCC/Clang vector extensions): one SSE
// register, the portable x86-64 build's widest. For the few loops where the compiler does
// not vectorise on its own (selects on masks, reductions in a fixed order).

#include <cstdint>
#include <cstring>

namespace viscache {

/// Four floats.
typedef float Lanes __attribute__((vector_size(16)));
/// Four comparison results: -1 where true, 0 where false.
typedef int32_t LaneMasks __attribute__((vector_size(16)));

/// Number of lanes in Lanes.
inline constexpr int kLanes = 4;

/// x in every lane.
inline Lanes splat(float x) { return Lanes{x, x, x, x}; }
/// kLanes floats from p (any alignment).
inline Lanes loadLanes(const float* p) {
    Lanes v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
/// Writes kLanes floats to p (any alignment).
inline void storeLanes(float* p, Lanes v) { std::memcpy(p, &v, sizeof v); }
/// a where m is true, b elsewhere, bit by bit.
inline Lanes select(LaneMasks m, Lanes a, Lanes b) {
    return (Lanes)((m & (LaneMasks)a) | (~m & (LaneMasks)b));
}

}  // namespace viscache
