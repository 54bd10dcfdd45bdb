#pragma once
// Arrays of hundreds of megabytes (cache maps) backed by transparent huge pages where the
// kernel offers them: 512x fewer page faults when first written, and far fewer TLB misses
// for the random reads of visibility queries.

#include <sys/mman.h>

#include <cstdlib>
#include <algorithm>
#include <cstring>
#include <new>
#include <type_traits>

namespace viscache {

/// A fixed-size, uninitialised array of trivially constructible T.
template <typename T>
class LargeArray {
    static_assert(std::is_trivially_default_constructible_v<T> && std::is_trivially_destructible_v<T>);

public:
    static constexpr size_t kHugePage = size_t(2) << 20;

    LargeArray() = default;
    explicit LargeArray(size_t count) : m_count(count) {
        size_t bytes = (count * sizeof(T) + kHugePage - 1) / kHugePage * kHugePage;
        if (bytes == 0) return;
        m_data = static_cast<T*>(std::aligned_alloc(kHugePage, bytes));
        if (!m_data) throw std::bad_alloc();
        // Advice only: without huge pages the array works the same, with 4 KiB pages.
        madvise(m_data, bytes, MADV_HUGEPAGE);
    }
    ~LargeArray() { std::free(m_data); }

    /// Writes one byte per 4 KiB page, so the kernel backs the array now (in parallel when
    /// `parallelFor` runs its chunks on several threads) rather than in the first loop
    /// that fills it.
    template <typename ParallelFor>
    void touch(ParallelFor&& parallelFor) {
        const size_t bytes = m_count * sizeof(T);
        auto* base = reinterpret_cast<unsigned char*>(m_data);
        const size_t chunks = (bytes + kHugePage - 1) / kHugePage;
        parallelFor(chunks, [=](size_t c) {
            for (size_t off = c * kHugePage; off < std::min(bytes, (c + 1) * kHugePage); off += 4096)
                base[off] = 0;
        });
    }
    LargeArray(LargeArray&& o) noexcept : m_data(o.m_data), m_count(o.m_count) {
        o.m_data = nullptr;
        o.m_count = 0;
    }
    LargeArray& operator=(LargeArray&& o) noexcept {
        std::swap(m_data, o.m_data);
        std::swap(m_count, o.m_count);
        return *this;
    }
    LargeArray(const LargeArray&) = delete;
    LargeArray& operator=(const LargeArray&) = delete;

    T& operator[](size_t i) { return m_data[i]; }
    const T& operator[](size_t i) const { return m_data[i]; }
    T* data() { return m_data; }
    const T* data() const { return m_data; }
    size_t size() const { return m_count; }

private:
    T* m_data = nullptr;
    size_t m_count = 0;
};

}  // namespace viscache
