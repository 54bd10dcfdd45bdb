#pragma once
// Instant radiosity's memo of cache records' visibility answers for the pixels of a tile
// (`ir --vpl-visibility cache`): the records VPLs share are asked once per tile.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "viscache/cache/query.h"

namespace viscache {

/// Records' answers (mapSees) for the pixels of one tile, held for the records of the last
/// kEntries VPLs' assignments. A record's answer for a pixel does not depend on the VPL
/// that asks, and VPLs near each other share records (bedroom: about 4200 assignments per
/// frame name about 1500 records), so most answers are computed once per tile instead of
/// once per VPL. Answers are computed in chunks of kChunk pixels, the chunks some VPL lights:
/// whole rows would hold half as many answers again as are asked; single pixels would cost
/// gathers in the loops that combine the rows.
struct RecordAnswers {
    static constexpr int kEntries = 32;
    static_assert(kEntries > kAssignedRecords, "a VPL's records must never evict each other");
    static constexpr int kChunk = 16;
    uint32_t slot[kEntries];
    uint64_t used[kEntries];
    uint64_t clock = 0;
    int pixels = 0;
    std::vector<float> values;  // kEntries x pixels; finite (0, or answers computed before)
    std::vector<uint8_t> done;  // kEntries x pixels / kChunk: chunk computed

    /// `count`: a multiple of kChunk.
    void reset(int count) {
        pixels = count;
        values.assign(size_t(kEntries) * size_t(count), 0.0f);
        done.assign(size_t(kEntries) * size_t(count / kChunk), 0);
        std::fill(slot, slot + kEntries, kInvalidId);
        std::fill(used, used + kEntries, uint64_t(0));
        clock = 0;
    }
    /// Holds nothing (the answers stay, finite; a chunk is computed before a lit pixel of it
    /// reads them).
    void forget() {
        std::fill(slot, slot + kEntries, kInvalidId);
        std::fill(used, used + kEntries, uint64_t(0));
        std::fill(done.begin(), done.end(), uint8_t(0));
        clock = 0;
    }
    /// Entry of record `s`: a held one, or that of the least recently used record, emptied
    /// (never one of the current VPL's records: those were just used).
    int of(uint32_t s);
    /// Record `slot`'s answers for the tile's pixels `tile` (count = pixels), computed where
    /// they are missing in the chunks marked in `litChunks`, in runs of up to kMaxBatch.
    const float* answersFor(const VisibilityCache& cache, uint32_t slot, const TargetBatch& tile,
                            const uint8_t* litChunks);

private:
    uint8_t* chunksDone(int e) { return &done[size_t(e) * size_t(pixels / kChunk)]; }
};

}  // namespace viscache
