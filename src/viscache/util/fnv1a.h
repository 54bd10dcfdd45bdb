#pragma once
// 64-bit FNV-1a (Fowler, Noll, Vo): a small, dependency-free hash for checksums of files and
// fingerprints of scenes. Not cryptographic: it catches corruption, not tampering.

#include <cstddef>
#include <cstdint>

namespace viscache {

/// Incremental 64-bit FNV-1a over byte ranges.
class Fnv1a {
public:
    static constexpr uint64_t kOffsetBasis = 0xcbf29ce484222325ull;
    static constexpr uint64_t kPrime = 0x100000001b3ull;

    /// Hashes `size` more bytes at `data`.
    void add(const void* data, size_t size) {
        const auto* bytes = static_cast<const unsigned char*>(data);
        uint64_t h = m_hash;
        for (size_t i = 0; i < size; ++i) {
            h ^= bytes[i];
            h *= kPrime;
        }
        m_hash = h;
    }
    /// The hash of everything added so far.
    uint64_t value() const { return m_hash; }

private:
    uint64_t m_hash = kOffsetBasis;
};

/// FNV-1a of one byte range.
inline uint64_t fnv1a(const void* data, size_t size) {
    Fnv1a h;
    h.add(data, size);
    return h.value();
}

}  // namespace viscache
