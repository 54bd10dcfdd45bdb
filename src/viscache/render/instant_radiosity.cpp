#include "viscache/render/instant_radiosity.h"

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <numeric>
#include <optional>

#include "viscache/render/film.h"
#include "viscache/render/record_answers.h"
#include "viscache/scene/lights/light_common.h"
#include "viscache/scene/lobe_mix.h"
#include "viscache/util/error.h"
#include "viscache/util/sampling.h"
#include "viscache/util/threads.h"

namespace viscache {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

/// The bits of x, y and z (10 each) interleaved: cells close in space get close codes.
uint32_t mortonCode(uint32_t x, uint32_t y, uint32_t z) {
    auto spread = [](uint32_t v) {
        v &= 0x3ffu;
        v = (v | (v << 16)) & 0x030000ffu;
        v = (v | (v << 8)) & 0x0300f00fu;
        v = (v | (v << 4)) & 0x030c30c3u;
        v = (v | (v << 2)) & 0x09249249u;
        return v;
    };
    return spread(x) | (spread(y) << 1) | (spread(z) << 2);
}

}  // namespace

std::string toString(VplVisibility v) {
    switch (v) {
        case VplVisibility::kExact: return "exact";
        case VplVisibility::kShadowMap: return "shadowmap";
        case VplVisibility::kCache: return "cache";
    }
    return "?";
}

std::optional<VplVisibility> parseVplVisibility(const std::string& s) {
    if (s == "exact") return VplVisibility::kExact;
    if (s == "shadowmap") return VplVisibility::kShadowMap;
    if (s == "cache") return VplVisibility::kCache;
    return std::nullopt;
}

IrTimings& IrTimings::operator+=(const IrTimings& o) {
    refine += o.refine;
    vpls += o.vpls;
    maps += o.maps;
    assign += o.assign;
    primary += o.primary;
    shade += o.shade;
    return *this;
}

InstantRadiosity::InstantRadiosity(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                   const InstantRadiositySettings& settings,
                                   VisibilityCache* cache, uint64_t seed)
    : m_accel(accel), m_scene(accel.scene()), m_camera(camera), m_settings(settings),
      m_cache(cache), m_seed(seed), m_lightSampler(accel.scene().lights) {
    for (const auto& light : m_scene.lights)
        if (light->isInfinite()) m_infiniteLights.push_back(light.get());
    const float radius = detail::boundingSphereRadius(accel.boundsMin(), accel.boundsMax());
    m_minDistanceSquared = sqr(std::max(0.0f, settings.clamp) * radius);
    if (settings.visibility == VplVisibility::kCache) {
        if (!cache) throw Error("ir: cache visibility needs a visibility cache");
        m_refinement = std::make_unique<FrameRefinement>(accel, *cache, seed, settings.utilityDecay);
    }
    if (settings.visibility == VplVisibility::kShadowMap) {
        m_mapLayout = std::make_unique<MapLayout>(settings.mapResolution);
        m_mapRenderer = std::make_unique<MapRenderer>(accel, *m_mapLayout);
    }
}

InstantRadiosity::~InstantRadiosity() = default;

void InstantRadiosity::beginPass(int pass) {
    IrTimings t;
    auto t0 = Clock::now();
    if (m_refinement && pass > 0 && m_settings.refineSteps > 0)
        t.refine = m_refinement->refine(m_settings.refineSteps);

    t0 = Clock::now();
    VplSettings vs;
    vs.paths = m_settings.vplPaths;
    vs.maxDepth = m_settings.maxDepth - 1;
    m_vpls = vs.maxDepth >= 1 ? traceVpls(m_accel, m_lightSampler, vs, hashSeed(m_seed, pass, 1))
                              : std::vector<Vpl>();
    m_vplOrder.resize(m_vpls.size());
    std::iota(m_vplOrder.begin(), m_vplOrder.end(), 0u);
    m_vplColor.resize(m_vpls.size());
    for (size_t i = 0; i < m_vpls.size(); ++i)
        m_vplColor[i] = m_vpls[i].lambertian ? m_vpls[i].power * m_vpls[i].albedo * kInvPi : Color();
    t.vpls = secondsSince(t0);

    if (!m_settings.assumeVisible && m_settings.visibility == VplVisibility::kShadowMap) {
        // The paper's reference: one map per VPL and frame, at the cache's map resolution.
        t0 = Clock::now();
        // Padded maps (DistanceMap); entries outside the disc are never rendered.
        const size_t texels = m_mapLayout->paddedCount();
        m_maps.resize(m_vpls.size() * texels, TexelDistance(TexelDistance::FromBits, kNoDistanceBits));
        m_mapFrames.resize(m_vpls.size());
        tbb::parallel_for(size_t(0), m_vpls.size(), [&](size_t i) {
            m_mapFrames[i] = Frame::fromNormal(m_vpls[i].ng);
            m_mapRenderer->renderDistances(m_vpls[i].p, m_mapFrames[i], &m_maps[i * texels]);
        });
        t.maps = secondsSince(t0);
    }
    if (!m_settings.assumeVisible && m_settings.visibility == VplVisibility::kCache) {
        // Each VPL is assigned its records once (paper 4.1).
        t0 = Clock::now();
        m_records.resize(m_vpls.size());
        tbb::parallel_for(size_t(0), m_vpls.size(), [&](size_t i) {
            m_records[i] = assignRecords(*m_cache, &m_refinement->grid(), m_vpls[i].p, m_vpls[i].ng);
        });
        if (m_settings.pixelEnd) m_unseen.find(*m_cache, m_vpls, m_records);
        else m_unseen = UnseenVpls{};
        // VPLs that share records shade one after another, so that a tile's answers from a
        // record are still held when the next VPL asks it (see RecordAnswers): in Morton
        // order of cells about the cache's scale (neighbouring VPLs share records), and by
        // their record triples within a cell.
        const Vec3 lo = m_accel.boundsMin();
        const float invCell = 1.0f / std::max(m_cache->scale(), 1e-6f);
        auto key = [&](uint32_t v) {
            std::array<uint32_t, kAssignedRecords> slots;
            slots.fill(kInvalidId);
            std::copy(m_records[v].slot, m_records[v].slot + m_records[v].count, slots.begin());
            std::sort(slots.begin(), slots.end());
            const Vec3 c = (m_vpls[v].p - lo) * invCell;
            auto axis = [](float x) { return uint32_t(std::clamp(x, 0.0f, 1023.0f)); };
            return std::make_pair(mortonCode(axis(c.x), axis(c.y), axis(c.z)), slots);
        };
        std::vector<std::pair<uint32_t, std::array<uint32_t, kAssignedRecords>>> keys(
            m_vpls.size());
        for (uint32_t v = 0; v < m_vpls.size(); ++v) keys[v] = key(v);
        std::sort(m_vplOrder.begin(), m_vplOrder.end(),
                  [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
        t.assign = secondsSince(t0);
    }
    m_timings += t;
    m_totalVpls += m_vpls.size();
    ++m_frames;
}

bool InstantRadiosity::renderPass(int pass, uint64_t seed, Film& film,
                                  std::atomic<uint64_t>& nonFinite) {
    const int width = film.width(), height = film.height();
    const size_t pixels = size_t(width) * height;
    m_points.resize(pixels);
    m_samplePoints.resize(pixels);
    IrTimings t;
    auto t0 = Clock::now();
    primaryPass(pass, seed, film);
    t.primary = secondsSince(t0);

    t0 = Clock::now();
    // Tiles of kTileSize^2 pixels, split further only to give every thread work.
    const int tilesX = (width + kTileSize - 1) / kTileSize, tilesY = (height + kTileSize - 1) / kTileSize;
    int split = 1;
    const int threads = workerThreads();
    while (tilesX * tilesY * split * split < 2 * threads && kTileSize / (2 * split) >= 16) split *= 2;
    const int tile = kTileSize / split;
    tbb::parallel_for(
        tbb::blocked_range2d<int>(0, height, tile, 0, width, tile),
        [&](const tbb::blocked_range2d<int>& r) {
            // Pixels with a vertex to light, gathered; whole tiles go through `shade`.
            static thread_local std::vector<ShadingPoint> local;
            static thread_local std::vector<int> index;
            static thread_local std::vector<Color> indirect;
            const size_t most = size_t(r.rows().size()) * r.cols().size();
            local.resize(most);
            index.resize(most);
            indirect.resize(most);
            int n = 0;
            for (int y = r.rows().begin(); y < r.rows().end(); ++y)
                for (int x = r.cols().begin(); x < r.cols().end(); ++x) {
                    const ShadingPoint& sp = m_points[size_t(y) * width + x];
                    if (sp.material) {
                        local[size_t(n)] = sp;
                        index[size_t(n++)] = y * width + x;
                    }
                }
            shade(local.data(), n, indirect.data());
            for (int k = 0; k < n; ++k) m_points[size_t(index[k])].base += indirect[k];
            for (int y = r.rows().begin(); y < r.rows().end(); ++y)
                for (int x = r.cols().begin(); x < r.cols().end(); ++x) {
                    Color c = m_points[size_t(y) * width + x].base;
                    if (!c.isFinite()) {
                        nonFinite.fetch_add(1, std::memory_order_relaxed);
                        c = Color();
                    }
                    film.addSample(x, y, m_samplePoints[size_t(y) * width + x], c);
                }
        },
        tbb::simple_partitioner());
    t.shade = secondsSince(t0);
    m_timings += t;
    return true;
}

Color InstantRadiosity::samplePixel(float px, float py, Rng& rng) const {
    ShadingPoint sp;
    if (!primaryVertex(px, py, rng, &sp)) return sp.base;
    Color L = sp.base + directLight(sp, rng);
    Color indirect;
    shade(&sp, 1, &indirect);
    return L + indirect;
}

}  // namespace viscache
