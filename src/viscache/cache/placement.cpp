#include "viscache/cache/placement.h"

#include <algorithm>

#include "viscache/cache/neighbours.h"
#include "viscache/util/frame.h"
#include "viscache/util/sampling.h"

namespace viscache {

namespace {

/// The largest weight from (p, n) to a nearby record (queryWeight: a record at p itself is
/// as strong a link as its orientation allows, not "far away" as w = 0 there would say).
float strongestLink(const VisibilityCache& cache, Vec3 p, Vec3 n) {
    uint32_t slots[RecordIndex::kMaxQuery];
    size_t k = cache.nearest(p, size_t(cache.config().neighbourCandidates), slots);
    float strongest = 0.0f;
    for (size_t i = 0; i < k; ++i) {
        const Record& r = cache.record(slots[i]);
        strongest = std::max(strongest, queryWeight(p, n, r.p, r.n, 1.0f / cache.scale()));
    }
    return strongest;
}

}  // namespace

std::optional<RecordCandidate> placeNear(const EmbreeScene& accel, const VisibilityCache& cache,
                                         uint32_t j, Rng& rng, const PlacementSettings& settings) {
    const Record& rj = cache.record(j);
    float df = 0.0f;
    for (uint32_t n : rj.neighbours)
        if (n != kInvalidId && cache.alive(n)) df = std::max(df, distance(rj.p, cache.record(n).p));
    if (!(df > 0.0f)) df = cache.scale();

    int wanted = settings.survivors;
    for (int attempt = 1; wanted >= 1; ++attempt, df *= 2.0f, wanted /= 2) {
        RecordCandidate best;
        float bestScore = kInfinity;
        int survivors = 0;
        const float offset = settings.discOffset * df + accel.epsilon();
        for (int s = 0; s < settings.samples && survivors < wanted; ++s) {
            Vec2 disc = sampleConcentricDisk(rng.next2D()) * (settings.discRadius * df);
            Vec3 q = rj.p + rj.n * offset + rj.frame.t * disc.x + rj.frame.b * disc.y;
            Ray ray{q, -rj.n, 0.0f, settings.maxHitDistance * df};
            SurfaceHit hit;
            if (!accel.intersect(ray, &hit)) continue;
            ++survivors;
            Vec3 n = faceForward(hit.ng, rj.n);
            // "Farthest from existing records": the candidate whose strongest link to any
            // record is weakest (SPEC 4).
            float score = strongestLink(cache, hit.p, n);
            if (score < bestScore) {
                bestScore = score;
                best.p = hit.p;
                best.n = n;
            }
        }
        if (survivors >= wanted) {
            best.attempts = attempt;
            return best;
        }
    }
    return std::nullopt;
}

uint32_t distributeInitialRecords(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                  VisibilityCache& cache,
                                  const InitialDistributionSettings& settings) {
    const uint32_t target = std::min(settings.count ? settings.count : cache.capacity(),
                                     cache.capacity());
    Vec3 lo = accel.boundsMin(), hi = accel.boundsMax();
    float radius = 0.05f * length(hi - lo);
    Rng rng(hashSeed(settings.seed, 0x1a1d));
    uint32_t placed = cache.size();
    int rejectedInARow = 0;
    // A proposal is rejected when a record within the radius faces the same way; records on
    // the two sides of a thin wall do not block each other.
    constexpr float kSameSide = 0.5f;
    constexpr int kShrinkAfter = 64;
    const size_t maxProposals = size_t(target) * 2000 + 100000;
    for (size_t proposals = 0; placed < target && proposals < maxProposals;) {
        Ray ray = camera.generateRay(rng.nextFloat() * camera.width(),
                                     rng.nextFloat() * camera.height());
        for (int bounce = 0; bounce < settings.maxBounces && placed < target; ++bounce) {
            SurfaceHit hit;
            if (!accel.intersect(ray, &hit)) break;
            ++proposals;
            Vec3 n = faceForward(hit.ng, -ray.dir);
            uint32_t slots[8];
            float d2[8];
            size_t k = cache.nearest(hit.p, 8, slots, d2);
            bool reject = false;
            for (size_t i = 0; i < k && !reject; ++i)
                reject = d2[i] < radius * radius && dot(cache.record(slots[i]).n, n) > kSameSide;
            if (reject) {
                if (++rejectedInARow >= kShrinkAfter) {
                    radius *= 0.9f;
                    rejectedInARow = 0;
                }
            } else {
                cache.addRecord(hit.p, n);
                ++placed;
                rejectedInARow = 0;
            }
            Vec3 dir = Frame::fromNormal(n).toWorld(sampleCosineHemisphere(rng.next2D()));
            ray = Ray{accel.offsetOrigin(hit.p, n, dir), dir};
        }
    }
    return placed;
}

}  // namespace viscache
