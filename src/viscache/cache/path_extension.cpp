#include "viscache/cache/path_extension.h"

#include <cassert>
#include <cmath>
#include <vector>

#include "viscache/cache/map_renderer.h"
#include "viscache/cache/paraboloid.h"
#include "viscache/util/frame.h"

namespace viscache {

std::optional<LookupMode> parseLookupMode(const std::string& name) {
    if (name == "snap") return LookupMode::kSnap;
    if (name == "snap-paper") return LookupMode::kSnapPaper;
    if (name == "march") return LookupMode::kMarch;
    if (name == "oracle") return LookupMode::kOracle;
    return std::nullopt;
}

const char* lookupModeName(LookupMode mode) {
    switch (mode) {
        case LookupMode::kSnap: return "snap";
        case LookupMode::kSnapPaper: return "snap-paper";
        case LookupMode::kMarch: return "march";
        case LookupMode::kOracle: return "oracle";
    }
    return "snap";
}

PathExtender::PathExtender(const EmbreeScene& accel, const VisibilityCache& cache,
                           const RecordGrid& grid)
    : m_accel(accel), m_cache(cache), m_grid(grid) {
    float diagonal = length(accel.boundsMax() - accel.boundsMin());
    m_marchMin = std::max(1e-4f * diagonal, 4.0f * accel.epsilon());
    m_marchMax = diagonal;
    m_mapOffset = MapRenderer::originOffsetFor(accel);
    m_epsilon = accel.epsilon();
    // The angle one texel spans at the map's centre (the widest: 4 / R radians).
    m_texelAngle = detail::texelAngle(0.0f, cache.layout().resolution());
}

void PathExtender::fromTexel(uint32_t record, int32_t texel, Vec3 p, CachedHit* hit) const {
    const Texel& t = m_cache.texels(record)[texel];
    SurfaceHit& s = hit->surface;
    s.p = p;
    s.ns = decodeOctahedral(t.normal);
    s.ng = s.ns;
    s.uv = Vec2(t.u, t.v);
    s.primId = kInvalidId;
    if (t.mesh == kNoTexelId) {
        s.meshId = s.materialId = s.lightId = kInvalidId;
    } else {
        const TriangleMesh& mesh = m_accel.scene().meshes[t.mesh];
        s.meshId = t.mesh;
        s.materialId = mesh.materialId;
        s.lightId = mesh.lightId;
    }
    hit->record = record;
}

bool PathExtender::snapPaper(const Pick& pick, Vec3 dir, CachedHit* hit) const {
    float t = distanceValue(m_cache.texels(pick.record)[pick.texel].distance);
    if (std::isinf(t)) return false;
    fromTexel(pick.record, pick.texel, pick.p + dir * t, hit);
    return true;
}

PathExtender::Snap PathExtender::planeSnap(const Pick& pick, Vec3 x, Vec3 dir,
                                           CachedHit* hit) const {
    Snap s;
    const float t = distanceValue(m_cache.texels(pick.record)[pick.texel].distance);
    if (std::isinf(t)) {
        // The record sees nothing along d; x's ray escapes too unless an occluder near x,
        // seen from the record's side, is in the way (the same points as below).
        s.state = Snap::kEscaped;
        s.rayPoints = rayCheckPoints(pick.p, x, dir, m_marchMax, m_texelAngle, s.pointAlong);
        return s;
    }
    fromTexel(pick.record, pick.texel, pick.p, hit);
    // The surface point the texel's ray found, and the plane through it.
    const Vec3 q = texelPoint(pick, pick.texelDir, t);
    const Vec3 n = hit->surface.ns;
    const float cosine = dot(dir, n);
    // Where the ray meets that plane, if it does so near q: farther away the plane says
    // little about the surface (a grazing ray, or one that passes the texel's surface).
    // The bound grows with the parallax and with the texel's footprint.
    if (!(std::abs(cosine) > kMinPlaneCosine)) return s;
    const float along = dot(q - x, n) / cosine;
    const Vec3 p = x + dir * along;
    const float reach =
        kPlaneReach * (distance(x, pick.p) + t * m_texelAngle) / std::abs(cosine);
    if (!(along > 0.0f) || lengthSquared(p - q) > reach * reach) return s;
    const Vec3 toP = p - pick.p;
    s.distance = length(toP);
    if (!(s.distance > 0.0f) || dot(toP, m_cache.record(pick.record).n) < 0.0f) return s;
    s.check = texelTowards(m_cache.record(pick.record), toP / s.distance, &s.checkDir);
    if (s.check < 0) return s;
    s.p = p;
    s.along = along;
    s.state = Snap::kCheck;
    s.rayPoints = rayCheckPoints(pick.p, x, dir, along, m_texelAngle, s.pointAlong);
    return s;
}

void PathExtender::checkRayPoints(const Pick& pick, Vec3 x, Vec3 dir, Snap* snap) const {
    snap->points = pointChecks(m_cache, pick.record, x, dir, snap->pointAlong, snap->rayPoints,
                               snap->pointChecks);
}

void PathExtender::checkRayPointsBatch(const Pick* picks, const Query* queries, size_t count,
                                       Snap* snaps) const {
    static_assert(PointCheckBatch::kMax >= kSnapGroup * kRayCheckPoints, "a group's points");
    static thread_local PointCheckBatch batch;
    uint32_t entry[PointCheckBatch::kMax];
    uint16_t bits[PointCheckBatch::kMax];
    uint8_t valid[PointCheckBatch::kMax];
    batch.count = 0;
    for (size_t i = 0; i < count; ++i) {
        const Snap& s = snaps[i];
        if (s.state == Snap::kExact) continue;
        const Record& r = m_cache.record(picks[i].record);
        const Query& q = queries[i];
        // The point as pointChecks forms it, so that both round alike.
        for (int k = 0; k < s.rayPoints; ++k) batch.add(r, q.x + q.dir * s.pointAlong[k]);
    }
    pointChecksBatch(m_cache.layout(), batch, entry, bits, valid);
    int next = 0;
    for (size_t i = 0; i < count; ++i) {
        Snap& s = snaps[i];
        if (s.state == Snap::kExact) continue;
        s.points = 0;
        for (int k = 0; k < s.rayPoints; ++k, ++next)
            if (valid[next]) s.pointChecks[s.points++] = {entry[next], bits[next]};
    }
}

Vec3 PathExtender::texelPoint(const Pick& pick, Vec3 texelDir, float t) const {
    // Maps store distances from the record's point, rendered from a point off it along its
    // normal (MapRenderer): the hit itself is there.
    const Vec3 n = m_cache.record(pick.record).n;
    return pick.p + n * m_mapOffset + texelDir * (t - m_mapOffset * dot(n, texelDir));
}

bool PathExtender::confirm(const Pick& pick, const Snap& snap, Vec3 x, Vec3 dir,
                           CachedHit* hit) const {
    const float t = distanceValue(m_cache.texels(pick.record)[pick.texel].distance);
    const Vec3 n = hit->surface.ns;  // the picked texel's plane
    if (snap.check != pick.texel) {
        // The texel towards the vertex must see a surface through it: the ray from x meets
        // the plane of what that texel saw within the tolerance, along the ray (so grazing
        // rays are held to it as well), and the payload is this texel's.
        const Texel& seen = m_cache.texels(pick.record)[snap.check];
        const float tc = distanceValue(seen.distance);
        if (std::isinf(tc)) return false;
        const Vec3 q = texelPoint(pick, snap.checkDir, tc);
        fromTexel(pick.record, snap.check, snap.p, hit);
        const float cosine = dot(dir, hit->surface.ns);
        if (!(std::abs(cosine) > kMinPlaneCosine)) return false;
        const float along = dot(q - x, hit->surface.ns) / cosine;
        if (!(std::abs(along - snap.along) <= kCheckTolerance * snap.distance)) return false;
    }
    if (!pointsFree(m_cache, pick.record, snap.pointChecks, snap.points)) return false;
    // Off the picked plane by the distance's rounding (relative 2^-11 for a half) and the
    // scene's epsilon, towards x: a shadow ray from the vertex must not start behind it.
    hit->surface.p =
        snap.p + n * (dot(dir, n) < 0.0f ? 1.0f : -1.0f) * (t * kHalfRounding + m_epsilon);
    return true;
}

PathExtender::Resolution PathExtender::resolveCached(const Pick& pick, const Snap& s, Vec3 x,
                                                     Vec3 dir, CachedHit* hit) const {
    if (s.state == Snap::kEscaped && pointsFree(m_cache, pick.record, s.pointChecks, s.points))
        return Resolution::kEscaped;
    if (s.state == Snap::kCheck && confirm(pick, s, x, dir, hit)) return Resolution::kHit;
    return Resolution::kNeedsExact;
}

bool PathExtender::resolve(const Pick& pick, const Snap& s, Vec3 x, Vec3 n, Vec3 dir,
                           CachedHit* hit) const {
    switch (resolveCached(pick, s, x, dir, hit)) {
        case Resolution::kEscaped: return false;
        case Resolution::kHit: return true;
        case Resolution::kNeedsExact: break;
    }
    return exact(x, n, dir, hit);
}

void PathExtender::exactBatch(const Query* queries, const uint32_t* which, size_t count,
                              CachedHit* hits, bool* found) const {
    Ray rays[kSnapGroup];
    SurfaceHit surfaces[kSnapGroup];
    bool hit[kSnapGroup];
    for (size_t begin = 0; begin < count; begin += kSnapGroup) {
        const size_t n = std::min(kSnapGroup, count - begin);
        for (size_t j = 0; j < n; ++j) {
            const Query& q = queries[which[begin + j]];
            rays[j] = Ray{m_accel.offsetOrigin(q.x, q.n, q.dir), q.dir};
        }
        m_accel.intersectStream(rays, n, surfaces, hit, false);
        for (size_t j = 0; j < n; ++j) {
            const uint32_t i = which[begin + j];
            found[i] = hit[j];
            if (!hit[j]) continue;
            hits[i].surface = surfaces[j];
            hits[i].record = kInvalidId;
        }
    }
}

bool PathExtender::snap(const Pick& pick, Vec3 x, Vec3 n, Vec3 dir, CachedHit* hit) const {
    Snap s = planeSnap(pick, x, dir, hit);
    if (s.state != Snap::kExact) checkRayPoints(pick, x, dir, &s);
    return resolve(pick, s, x, n, dir, hit);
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
    hit->surface = h;
    hit->record = kInvalidId;
    return true;
}

PathExtender::Candidate PathExtender::choose(Vec3 x, Vec3 n, Vec3 dir, float u,
                                             LookupMode mode) const {
    // Only records whose hemisphere holds dir can answer; the grid picks among them by w.
    Candidate result;
    if (!m_grid.pick(x, n, dir, u, &result.slot, &result.serial, behindSlope(mode)))
        return Candidate{};
    return result;
}

void PathExtender::chooseBatch(const Query* queries, size_t count, LookupMode mode,
                               Candidate* out) const {
    assert(count <= kSnapGroup);
    RecordGrid::PickQuery picks[kSnapGroup];
    uint32_t slot[kSnapGroup], serial[kSnapGroup];
    for (size_t i = 0; i < count; ++i)
        picks[i] = {queries[i].x, queries[i].n, queries[i].dir, queries[i].u};
    m_grid.pickBatch(picks, count, slot, serial, behindSlope(mode));
    for (size_t i = 0; i < count; ++i)
        out[i] = slot[i] == kInvalidId ? Candidate{} : Candidate{slot[i], serial[i]};
}

int32_t PathExtender::texelTowards(const Record& r, Vec3 dir, Vec3* centre) const {
    const Vec3 local = r.frame.toLocal(dir);
    const MapLayout& layout = m_cache.layout();
    const int R = layout.resolution();
    int ix, iy;
    paraboloid::texelOf(Vec3(local.x, local.y, std::max(local.z, 0.0f)), R, &ix, &iy);
    const MapLayout::Row& row = layout.row(iy);
    if (row.end <= row.begin) return -1;
    // As MapLayout::indexOf: a direction just inside the rim takes its row's nearest texel.
    ix = clamp(ix, row.begin, row.end - 1);
    *centre = r.frame.toWorld(paraboloid::toDirection(paraboloid::texelCentre(ix, iy, R)));
    return int32_t(row.offset + uint32_t(ix - row.begin));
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
    result.texel = texelTowards(r, dir, &result.texelDir);
    return result;
}

bool PathExtender::extend(Vec3 x, Vec3 n, Vec3 dir, float u, LookupMode mode,
                          CachedHit* hit) const {
    if (mode == LookupMode::kOracle) return exact(x, n, dir, hit);
    Pick p = locate(choose(x, n, dir, u, mode), dir);
    if (p.record == kInvalidId || p.texel < 0) return exact(x, n, dir, hit);
    switch (mode) {
        case LookupMode::kSnap: return snap(p, x, n, dir, hit);
        case LookupMode::kSnapPaper: return snapPaper(p, dir, hit);
        default: return march(p.record, x, dir, hit);
    }
}

void PathExtender::snapBatch(const Query* queries, size_t count, CachedHit* hits, bool* found,
                             LookupMode mode) const {
    assert(mode == LookupMode::kSnap || mode == LookupMode::kSnapPaper);
    const bool paper = mode == LookupMode::kSnapPaper;
    // Passes over groups of queries, each starting the memory reads the next one needs, so
    // that a group's misses are in flight together: grid cells, then the chosen records,
    // then their texels. Each prefetch sits in a loop of its own: a prefetch that misses the
    // TLB holds its place in the reorder buffer until the page walk ends, and with a pick's
    // arithmetic between two of them only one or two walks would overlap.
    // The queries that the cache cannot answer are traced together at the end, as a stream.
    Candidate candidates[kSnapGroup];
    Pick picks[kSnapGroup];
    Snap snaps[kSnapGroup];
    static thread_local std::vector<uint32_t> needExact;
    needExact.clear();
    for (size_t begin = 0; begin < count; begin += kSnapGroup) {
        const size_t n = std::min(kSnapGroup, count - begin);
        chooseBatch(queries + begin, n, mode, candidates);
        for (size_t i = 0; i < n; ++i)
            if (candidates[i].slot != kInvalidId) m_cache.prefetchRecord(candidates[i].slot);
        for (size_t i = 0; i < n; ++i) picks[i] = locate(candidates[i], queries[begin + i].dir);
        for (size_t i = 0; i < n; ++i)
            if (picks[i].record != kInvalidId && picks[i].texel >= 0)
                __builtin_prefetch(&m_cache.texels(picks[i].record)[picks[i].texel]);
        if (paper) {
            for (size_t i = 0; i < n; ++i) {
                if (picks[i].record == kInvalidId || picks[i].texel < 0)
                    needExact.push_back(uint32_t(begin + i));
                else
                    found[begin + i] = snapPaper(picks[i], queries[begin + i].dir, &hits[begin + i]);
            }
            continue;
        }
        for (size_t i = 0; i < n; ++i) {
            const Query& q = queries[begin + i];
            snaps[i] = picks[i].record == kInvalidId || picks[i].texel < 0
                           ? Snap{}
                           : planeSnap(picks[i], q.x, q.dir, &hits[begin + i]);
        }
        checkRayPointsBatch(picks, queries + begin, n, snaps);
        for (size_t i = 0; i < n; ++i) {
            if (snaps[i].state == Snap::kExact) continue;
            if (snaps[i].state == Snap::kCheck)
                __builtin_prefetch(&m_cache.texels(picks[i].record)[snaps[i].check]);
            const DistanceMap map = m_cache.distanceMap(picks[i].record);
            for (int k = 0; k < snaps[i].points; ++k)
                __builtin_prefetch(&map.base[snaps[i].pointChecks[k].entry]);
        }
        for (size_t i = 0; i < n; ++i) {
            const Query& q = queries[begin + i];
            switch (resolveCached(picks[i], snaps[i], q.x, q.dir, &hits[begin + i])) {
                case Resolution::kEscaped: found[begin + i] = false; break;
                case Resolution::kHit: found[begin + i] = true; break;
                case Resolution::kNeedsExact: needExact.push_back(uint32_t(begin + i)); break;
            }
        }
    }
    exactBatch(queries, needExact.data(), needExact.size(), hits, found);
}

}  // namespace viscache
