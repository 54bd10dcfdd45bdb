#pragma once
// Which SIMD instruction set the project's own kernels run on. They are compiled for every
// x86-64 target Google Highway knows (SSSE3, SSE4, AVX2, AVX-512) into one portable binary,
// and each call dispatches to the best one this CPU supports, as Embree does for its own.

#include <string>

namespace viscache {

/// Highway's name of the target the kernels dispatch to on this CPU ("AVX3" is AVX-512,
/// "EMU128" the portable fallback): what `viscache --version` prints and every bench JSON
/// records as `isa`.
std::string simdTarget();

}  // namespace viscache
