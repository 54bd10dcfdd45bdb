// Compiled once per Highway target (foreach_target.h re-includes this file); the exported
// functions dispatch to the best target of the CPU they run on.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "viscache/render/ir_lanes.cpp"
#include "viscache/render/ir_lanes.h"

#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace viscache {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

bool GeometryTerms(const TileGeometry& tile, const VplGeometry& vpl, float minD2, float* G,
                   uint8_t* lit) {
    const hn::ScalableTag<float> d;
    const size_t N = hn::Lanes(d);
    const auto vx = hn::Set(d, vpl.p.x), vy = hn::Set(d, vpl.p.y), vz = hn::Set(d, vpl.p.z);
    const auto nx = hn::Set(d, vpl.n.x), ny = hn::Set(d, vpl.n.y), nz = hn::Set(d, vpl.n.z);
    const auto gx = hn::Set(d, vpl.ng.x), gy = hn::Set(d, vpl.ng.y), gz = hn::Set(d, vpl.ng.z);
    const auto zero = hn::Zero(d), clampD2 = hn::Set(d, minD2);
    bool any = false;
    for (int c = 0; c * kIrChunk < tile.count; ++c) {
        auto litMask = hn::Lt(zero, zero);  // all false
        for (size_t i = size_t(c) * kIrChunk; i < size_t(c + 1) * kIrChunk; i += N) {
            const auto dx = hn::Sub(vx, hn::LoadU(d, tile.px + i));
            const auto dy = hn::Sub(vy, hn::LoadU(d, tile.py + i));
            const auto dz = hn::Sub(vz, hn::LoadU(d, tile.pz + i));
            const auto d2 = hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz));
            const auto cx = hn::Add(hn::Add(hn::Mul(hn::LoadU(d, tile.nx + i), dx),
                                            hn::Mul(hn::LoadU(d, tile.ny + i), dy)),
                                    hn::Mul(hn::LoadU(d, tile.nz + i), dz));
            const auto cgx = hn::Add(hn::Add(hn::Mul(hn::LoadU(d, tile.gx + i), dx),
                                             hn::Mul(hn::LoadU(d, tile.gy + i), dy)),
                                     hn::Mul(hn::LoadU(d, tile.gz + i), dz));
            const auto cy =
                hn::Neg(hn::Add(hn::Add(hn::Mul(nx, dx), hn::Mul(ny, dy)), hn::Mul(nz, dz)));
            const auto cgy =
                hn::Neg(hn::Add(hn::Add(hn::Mul(gx, dx), hn::Mul(gy, dy)), hn::Mul(gz, dz)));
            const auto front = hn::And(hn::And(hn::Gt(cx, zero), hn::Gt(cgx, zero)),
                                       hn::And(hn::Gt(cy, zero), hn::Gt(cgy, zero)));
            // cos_x cos_y / d^2 = (n_x . d)(n_y . -d) / d^4 before clamping d^2 from below.
            const auto g = hn::Div(hn::Mul(cx, cy), hn::Mul(d2, hn::Max(d2, clampD2)));
            const auto value = hn::IfThenElseZero(front, g);
            hn::StoreU(value, d, G + i);
            litMask = hn::Or(litMask, hn::Gt(value, zero));
        }
        lit[c] = !hn::AllFalse(d, litMask);
        any |= lit[c] != 0;
    }
    return any;
}

void DirectionsTowards(const float* px, const float* py, const float* pz, int count, Vec3 target,
                       float* ux, float* uy, float* uz) {
    const hn::ScalableTag<float> d;
    const auto tx = hn::Set(d, target.x), ty = hn::Set(d, target.y), tz = hn::Set(d, target.z);
    const auto one = hn::Set(d, 1.0f);
    for (size_t i = 0; i < size_t(count); i += hn::Lanes(d)) {
        const auto dx = hn::Sub(tx, hn::LoadU(d, px + i));
        const auto dy = hn::Sub(ty, hn::LoadU(d, py + i));
        const auto dz = hn::Sub(tz, hn::LoadU(d, pz + i));
        // As normalize(): the vector times 1 / its length.
        const auto d2 = hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz));
        const auto inv = hn::Div(one, hn::Sqrt(d2));
        hn::StoreU(hn::Mul(dx, inv), d, ux + i);
        hn::StoreU(hn::Mul(dy, inv), d, uy + i);
        hn::StoreU(hn::Mul(dz, inv), d, uz + i);
    }
}

void ToLocal(const float* x, const float* y, const float* z, int count, const Frame& frame,
             float* lx, float* ly, float* lz) {
    const hn::ScalableTag<float> d;
    const auto tx = hn::Set(d, frame.t.x), ty = hn::Set(d, frame.t.y), tz = hn::Set(d, frame.t.z);
    const auto bx = hn::Set(d, frame.b.x), by = hn::Set(d, frame.b.y), bz = hn::Set(d, frame.b.z);
    const auto nx = hn::Set(d, frame.n.x), ny = hn::Set(d, frame.n.y), nz = hn::Set(d, frame.n.z);
    for (size_t i = 0; i < size_t(count); i += hn::Lanes(d)) {
        const auto vx = hn::LoadU(d, x + i), vy = hn::LoadU(d, y + i), vz = hn::LoadU(d, z + i);
        // As Frame::toLocal: dot(v, t), dot(v, b), dot(v, n).
        hn::StoreU(hn::Add(hn::Add(hn::Mul(vx, tx), hn::Mul(vy, ty)), hn::Mul(vz, tz)), d, lx + i);
        hn::StoreU(hn::Add(hn::Add(hn::Mul(vx, bx), hn::Mul(vy, by)), hn::Mul(vz, bz)), d, ly + i);
        hn::StoreU(hn::Add(hn::Add(hn::Mul(vx, nx), hn::Mul(vy, ny)), hn::Mul(vz, nz)), d, lz + i);
    }
}

int LitAmong(const float* GV, const int32_t* pixels, int count, int32_t* which, float* gv) {
    const hn::ScalableTag<float> d;
    const hn::RebindToSigned<decltype(d)> di;
    const size_t N = hn::Lanes(d);
    const auto zero = hn::Zero(d);
    size_t n = 0, k = 0;
    for (; k + N <= size_t(count); k += N) {
        const auto v =
            pixels ? hn::GatherIndex(d, GV, hn::LoadU(di, pixels + k)) : hn::LoadU(d, GV + k);
        const auto lit = hn::Gt(v, zero);
        hn::CompressStore(hn::Iota(di, int32_t(k)), hn::RebindMask(di, lit), di, which + n);
        n += hn::CompressStore(v, lit, d, gv + n);
    }
    for (; k < size_t(count); ++k) {
        const float v = GV[pixels ? size_t(pixels[k]) : k];
        if (!(v > 0.0f)) continue;
        which[n] = int32_t(k);
        gv[n++] = v;
    }
    return int(n);
}

void VisibleGeometry(const float* G, const float* V, int count, float* GV) {
    const hn::ScalableTag<float> d;
    const auto zero = hn::Zero(d);
    for (size_t i = 0; i < size_t(count); i += hn::Lanes(d)) {
        const auto gv = hn::Mul(hn::LoadU(d, G + i), hn::Max(zero, hn::LoadU(d, V + i)));
        hn::StoreU(hn::IfThenElseZero(hn::Gt(gv, zero), gv), d, GV + i);
    }
}

int PixelEndVisibility(const int32_t* record, const float* answers, const float* G, int count,
                       float* visibility, float* litLeft, float* answered, uint8_t* leftChunks) {
    const hn::ScalableTag<float> d;
    const hn::RebindToSigned<decltype(d)> di;
    const size_t N = hn::Lanes(d);
    const auto zero = hn::Zero(d), one = hn::Set(d, 1.0f), minusOne = hn::Set(d, -1.0f);
    auto lost = hn::Zero(di);
    for (int c = 0; c * kIrChunk < count; ++c) {
        auto chunkLeft = hn::Lt(zero, zero);  // all false
        for (size_t i = size_t(c) * kIrChunk; i < size_t(c + 1) * kIrChunk; i += N) {
            const auto a = hn::GatherIndex(d, answers, hn::LoadU(di, record + i));
            const auto missed = hn::Lt(a, zero);
            hn::StoreU(hn::IfThenElse(missed, minusOne, a), d, visibility + i);
            const auto g = hn::LoadU(d, G + i);
            const auto lit = hn::Gt(g, zero);
            const auto left = hn::And(missed, lit);
            hn::StoreU(hn::IfThenElseZero(left, g), d, litLeft + i);
            const auto gotAnswer = hn::IfThenElseZero(hn::AndNot(missed, lit), one);
            hn::StoreU(hn::Add(hn::LoadU(d, answered + i), gotAnswer), d, answered + i);
            chunkLeft = hn::Or(chunkLeft, left);
            lost = hn::Sub(lost, hn::VecFromMask(di, hn::RebindMask(di, left)));
        }
        leftChunks[c] = !hn::AllFalse(d, chunkLeft);
    }
    return int(hn::GetLane(hn::SumOfLanes(di, lost)));
}

void AccumulateWeighted(const float* GV, const float* weight, Color colour, int count, float* r,
                        float* g, float* b) {
    const hn::ScalableTag<float> d;
    const auto cr = hn::Set(d, colour.r), cg = hn::Set(d, colour.g), cb = hn::Set(d, colour.b);
    for (size_t i = 0; i < size_t(count); i += hn::Lanes(d)) {
        const auto gv = hn::Mul(hn::LoadU(d, GV + i), hn::LoadU(d, weight + i));
        hn::StoreU(hn::Add(hn::LoadU(d, r + i), hn::Mul(cr, gv)), d, r + i);
        hn::StoreU(hn::Add(hn::LoadU(d, g + i), hn::Mul(cg, gv)), d, g + i);
        hn::StoreU(hn::Add(hn::LoadU(d, b + i), hn::Mul(cb, gv)), d, b + i);
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace viscache
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace viscache {

HWY_EXPORT(GeometryTerms);
HWY_EXPORT(DirectionsTowards);
HWY_EXPORT(ToLocal);
HWY_EXPORT(LitAmong);
HWY_EXPORT(VisibleGeometry);
HWY_EXPORT(AccumulateWeighted);
HWY_EXPORT(PixelEndVisibility);

bool geometryTerms(const TileGeometry& tile, const VplGeometry& vpl, float minDistanceSquared,
                   float* G, uint8_t* lit) {
    return HWY_DYNAMIC_DISPATCH(GeometryTerms)(tile, vpl, minDistanceSquared, G, lit);
}

void directionsTowards(const float* px, const float* py, const float* pz, int count, Vec3 target,
                       float* ux, float* uy, float* uz) {
    HWY_DYNAMIC_DISPATCH(DirectionsTowards)(px, py, pz, count, target, ux, uy, uz);
}

void toLocal(const float* x, const float* y, const float* z, int count, const Frame& frame,
             float* lx, float* ly, float* lz) {
    HWY_DYNAMIC_DISPATCH(ToLocal)(x, y, z, count, frame, lx, ly, lz);
}

int litAmong(const float* GV, const int32_t* pixels, int count, int32_t* which, float* gv) {
    return HWY_DYNAMIC_DISPATCH(LitAmong)(GV, pixels, count, which, gv);
}

void visibleGeometry(const float* G, const float* V, int count, float* GV) {
    HWY_DYNAMIC_DISPATCH(VisibleGeometry)(G, V, count, GV);
}

int pixelEndVisibility(const int32_t* record, const float* answers, const float* G, int count,
                       float* visibility, float* litLeft, float* answered, uint8_t* leftChunks) {
    return HWY_DYNAMIC_DISPATCH(PixelEndVisibility)(record, answers, G, count, visibility, litLeft,
                                                    answered, leftChunks);
}

void accumulateWeighted(const float* GV, const float* weight, Color colour, int count, float* r,
                        float* g, float* b) {
    HWY_DYNAMIC_DISPATCH(AccumulateWeighted)(GV, weight, colour, count, r, g, b);
}

}  // namespace viscache
#endif
