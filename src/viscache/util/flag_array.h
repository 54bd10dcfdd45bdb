#pragma once
// Per-batch found/blocked flags for the batch interfaces, which take bool*: std::vector<bool>
// packs bits and has no data(), and batch loops that run once per tile must not allocate.

#include <cstddef>
#include <memory>

namespace viscache {

/// An array of flags that only grows (keep one per thread for a batch loop's scratch).
class FlagArray {
public:
    /// At least `count` flags, uninitialised; reallocates only to grow.
    bool* atLeast(size_t count) {
        if (m_capacity < count) {
            m_flags.reset(new bool[count]);
            m_capacity = count;
        }
        return m_flags.get();
    }

private:
    std::unique_ptr<bool[]> m_flags;
    size_t m_capacity = 0;
};

}  // namespace viscache
