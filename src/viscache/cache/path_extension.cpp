#include "viscache/cache/path_extension.h"

#include <cmath>

#include "viscache/util/frame.h"

namespace viscache {

PathExtender::PathExtender(const EmbreeScene& accel, const VisibilityCache& cache,
                           const RecordGrid& grid)
    : m_accel(accel), m_cache(cache), m_grid(grid) {
    float diagonal = length(accel.boundsMax() - accel.boundsMin());
    m_marchMin = std::max(1e-4f * diagonal, 4.0f * accel.epsilon());
    m_marchMax = diagonal;
}

void PathExtender::fromTexel(uint32_t record, int32_t texel, Vec3 p, CachedHit* hit) const {
    const Texel& t = m_cache.texels(record)[texel];
    hit->p = p;
    hit->ns = decodeOctahedral(t.normal);
    hit->uv = Vec2(t.u, t.v);
    hit->meshId = t.mesh == kNoTexelId ? kInvalidId : t.mesh;
    hit->materialId = t.mesh == kNoTexelId ? kInvalidId : m_accel.scene().meshes[t.mesh].materialId;
    hit->record = record;
}

bool PathExtender::snapPicked(const Pick& pick, Vec3 dir, CachedHit* hit) const {
    float t = distanceValue(m_cache.texels(pick.record)[pick.texel].distance);
    if (std::isinf(t)) return false;
    fromTexel(pick.record, pick.texel, pick.p + dir * t, hit);
    return true;
}

bool PathExtender::march(uint32_t record, Vec3 x, Vec3 dir, CachedHit* hit) const {
    const Record& r = m_cache.record(record);
    // A sample s of the ray is "behind" the height field when the record sees a surface
    // nearer than s along the direction towards s; the first such sample brackets the hit.
    auto behind = [&](float t, int32_t* texel, float* depth) {
        Vec3 s = x + dir * t;
        Vec3 toS = s - r.p;
        float dist = length(toS);
        if (!(dist > 0.0f)) return false;
        *texel = m_cache.texelOf(record, toS / dist);
        if (*texel < 0) return false;  // below the record's horizon: no information
        *depth = distanceValue(m_cache.texels(record)[*texel].distance);
        return *depth <= dist;
    };
    const float ratio = std::pow(m_marchMax / m_marchMin, 1.0f / float(kMarchSteps - 1));
    float tPrev = 0.0f, t = m_marchMin;
    int32_t texel = -1;
    float depth = 0.0f;
    for (int k = 0; k < kMarchSteps; ++k, tPrev = t, t *= ratio) {
        if (!behind(t, &texel, &depth)) continue;
        // Bisect between the last sample in front and the first one behind.
        float lo = tPrev, hi = t;
        for (int i = 0; i < 6; ++i) {
            float mid = 0.5f * (lo + hi);
            int32_t te;
            float de;
            if (behind(mid, &te, &de)) {
                hi = mid;
                texel = te;
                depth = de;
            } else {
                lo = mid;
            }
        }
        Vec3 s = x + dir * hi;
        Vec3 toS = normalize(s - r.p);
        fromTexel(record, texel, r.p + toS * depth, hit);
        return true;
    }
    return false;
}

bool PathExtender::exact(Vec3 x, Vec3 n, Vec3 dir, CachedHit* hit) const {
    SurfaceHit h;
    if (!m_accel.intersect(Ray{m_accel.offsetOrigin(x, n, dir), dir}, &h)) return false;
    hit->p = h.p;
    hit->ns = h.ns;
    hit->uv = h.uv;
    hit->materialId = h.materialId;
    hit->meshId = h.meshId;
    hit->record = kInvalidId;
    return true;
}

PathExtender::Candidate PathExtender::choose(Vec3 x, Vec3 n, Vec3 dir, float u) const {
    // Only records whose hemisphere holds dir can answer; the grid picks among them by w.
    Candidate result;
    if (!m_grid.pick(x, n, dir, u, &result.slot, &result.serial)) return Candidate{};
    return result;
}

PathExtender::Pick PathExtender::locate(Candidate candidate, Vec3 dir) const {
    Pick result;
    // A slot reused since the grid copied it would answer from another place.
    if (candidate.slot == kInvalidId ||
        !RecordGrid::candidateIsCurrent(m_cache, candidate.slot, candidate.serial))
        return result;
    const Record& r = m_cache.record(candidate.slot);
    result.record = candidate.slot;
    result.p = r.p;
    Vec3 local = r.frame.toLocal(dir);
    result.texel = m_cache.layout().indexOf(Vec3(local.x, local.y, std::max(local.z, 0.0f)));
    return result;
}

bool PathExtender::extend(Vec3 x, Vec3 n, Vec3 dir, float u, LookupMode mode,
                          CachedHit* hit) const {
    if (mode == LookupMode::kOracle) return exact(x, n, dir, hit);
    Pick p = locate(choose(x, n, dir, u), dir);
    if (p.record == kInvalidId || p.texel < 0) return exact(x, n, dir, hit);
    return mode == LookupMode::kSnap ? snapPicked(p, dir, hit) : march(p.record, x, dir, hit);
}

void PathExtender::snapBatch(const Query* queries, size_t count, CachedHit* hits,
                             bool* found) const {
    // Passes over groups of queries, each starting the memory reads the next one needs, so
    // that a group's misses are in flight together: grid cells, then the chosen records,
    // then their texels. Each prefetch sits in a loop of its own: a prefetch that misses the
    // TLB holds its place in the reorder buffer until the page walk ends, and with a pick's
    // arithmetic between two of them only one or two walks would overlap.
    constexpr size_t kBatch = 64;
    Candidate candidates[kBatch];
    Pick picks[kBatch];
    for (size_t begin = 0; begin < count; begin += kBatch) {
        const size_t n = std::min(kBatch, count - begin);
        for (size_t i = 0; i < n; ++i) {
            const Query& q = queries[begin + i];
            m_grid.prefetch(q.x, q.n);
        }
        for (size_t i = 0; i < n; ++i) {
            const Query& q = queries[begin + i];
            candidates[i] = choose(q.x, q.n, q.dir, q.u);
        }
        for (size_t i = 0; i < n; ++i)
            if (candidates[i].slot != kInvalidId) m_cache.prefetchRecord(candidates[i].slot);
        for (size_t i = 0; i < n; ++i) picks[i] = locate(candidates[i], queries[begin + i].dir);
        for (size_t i = 0; i < n; ++i)
            if (picks[i].record != kInvalidId && picks[i].texel >= 0)
                __builtin_prefetch(&m_cache.texels(picks[i].record)[picks[i].texel]);
        for (size_t i = 0; i < n; ++i) {
            const Query& q = queries[begin + i];
            if (picks[i].record == kInvalidId || picks[i].texel < 0)
                found[begin + i] = exact(q.x, q.n, q.dir, &hits[begin + i]);
            else
                found[begin + i] = snapPicked(picks[i], q.dir, &hits[begin + i]);
        }
    }
}

}  // namespace viscache
