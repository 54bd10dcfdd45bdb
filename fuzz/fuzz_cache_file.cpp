// Fuzzes the cache-file reader (docs/cache_file_format.md) through readCacheSummary and
// loadCache, the entry points of `viscache cache inspect` and `render --cache`. Both read a
// path, so the bytes go through a temporary file. A viscache::Error is the expected outcome
// of a damaged file; anything else (a crash, a sanitizer report, a huge allocation, a hang)
// is a bug.
//
// Every section of the file ends in an FNV-1a checksum, which random mutations almost never
// keep right, so each input is read twice: as it is (the checksum checks themselves), then
// with the scene fingerprint set to the Cornell box's and every checksum recomputed, as a
// broken writer would produce it: that reaches the field checks and loading behind them.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "viscache/cache/persistence.h"
#include "viscache/cache/scene_fingerprint.h"
#include "viscache/cache/texel.h"
#include "viscache/scene/default_scenes.h"
#include "viscache/util/error.h"
#include "viscache/util/fnv1a.h"

namespace {

// Offsets of the layout (docs/cache_file_format.md; persistence.cpp).
constexpr size_t kFingerprintAt = 16;
constexpr size_t kTexelsAt = 52;
constexpr size_t kHeaderChecksumAt = 64;
constexpr size_t kHeaderBytes = 72;
constexpr size_t kEntryBytes = 64;
constexpr size_t kTexelBytes = sizeof(viscache::Texel);  // 16: format version 2

// loadCache allocates the whole capacity the header names (the file's size bounds only the
// records); it refuses more than the machine's memory by design, so the fuzzer loads only
// caches that fit its own memory limit and reads the rest through readCacheSummary alone.
constexpr size_t kMaxLoadBytes = size_t(4) << 20;

void putU64(std::vector<uint8_t>& b, size_t at, uint64_t v) {
    for (int i = 0; i < 8; ++i) b[at + i] = uint8_t(v >> (8 * i));
}

uint32_t getU32(const std::vector<uint8_t>& b, size_t at) {
    return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 |
           uint32_t(b[at + 3]) << 24;
}

/// Sets the fingerprint and recomputes the header's and every whole section's checksum.
void repair(std::vector<uint8_t>& b, uint64_t fingerprint) {
    if (b.size() < kHeaderBytes) return;
    putU64(b, kFingerprintAt, fingerprint);
    putU64(b, kHeaderChecksumAt, viscache::fnv1a(b.data(), kHeaderChecksumAt));
    const uint64_t section = kEntryBytes + uint64_t(getU32(b, kTexelsAt)) * kTexelBytes + 8;
    for (uint64_t at = kHeaderBytes; at + section <= b.size(); at += section)
        putU64(b, size_t(at + section - 8), viscache::fnv1a(b.data() + at, size_t(section - 8)));
}

struct Fixture {
    viscache::Scene scene = viscache::makeCornellBox();
    uint64_t fingerprint = viscache::sceneFingerprint(scene);
    std::string path;

    Fixture() {
        // In memory where there is a tmpfs: a file is written for every input.
        const char* env = std::getenv("TMPDIR");
        const std::string dir = env && *env                      ? env
                                : access("/dev/shm", W_OK) == 0 ? "/dev/shm"
                                                                : "/tmp";
        path = dir + "/viscache-fuzz-" + std::to_string(getpid()) + ".vcache";
    }
    ~Fixture() { std::remove(path.c_str()); }

    void write(const std::vector<uint8_t>& bytes) const {
        FILE* f = std::fopen(path.c_str(), "wb");
        if (!f) std::abort();
        if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size())
            std::abort();
        std::fclose(f);
    }

    void read(const std::vector<uint8_t>& bytes) const {
        write(bytes);
        try {
            viscache::CacheFileSummary s = viscache::readCacheSummary(path);
            if (s.memoryBytes <= kMaxLoadBytes) {
                auto cache = viscache::loadCache(path, scene);
                if (cache->liveSlots().size() != s.records()) __builtin_trap();
            }
        } catch (const viscache::Error&) {
        }
    }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const Fixture fixture;
    std::vector<uint8_t> bytes(data, data + size);
    fixture.read(bytes);
    const std::vector<uint8_t> original = bytes;
    repair(bytes, fixture.fingerprint);
    if (bytes != original) fixture.read(bytes);
    return 0;
}
