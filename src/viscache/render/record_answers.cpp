#include "viscache/render/record_answers.h"

namespace viscache {

int RecordAnswers::of(uint32_t s) {
    ++clock;
    int victim = 0;
    for (int e = 0; e < kEntries; ++e) {
        if (slot[e] == s) {
            used[e] = clock;
            return e;
        }
        if (used[e] < used[victim]) victim = e;
    }
    slot[victim] = s;
    used[victim] = clock;
    std::fill_n(chunksDone(victim), pixels / kChunk, uint8_t(0));
    return victim;
}

const float* RecordAnswers::answersFor(const VisibilityCache& cache, uint32_t slot,
                                       const TargetBatch& tile, const uint8_t* litChunks) {
    const int e = of(slot);
    float* answers = &values[size_t(e) * size_t(pixels)];
    uint8_t* computed = chunksDone(e);
    const Record& rec = cache.record(slot);
    const int chunks = pixels / kChunk;
    for (int ch = 0; ch < chunks;) {
        if (!litChunks[ch] || computed[ch]) {
            ++ch;
            continue;
        }
        const int first = ch;
        while (ch < chunks && litChunks[ch] && !computed[ch] &&
               (ch - first + 1) * kChunk <= kMaxBatch)
            computed[ch++] = 1;
        const int b0 = first * kChunk;
        mapSeesBatch(cache.layout(), cache.distanceMap(slot), rec.p, rec.frame,
                     TargetBatch{tile.x + b0, tile.y + b0, tile.z + b0, tile.nx + b0, tile.ny + b0,
                                 tile.nz + b0, (ch - first) * kChunk},
                     answers + b0);
    }
    return answers;
}

}  // namespace viscache
