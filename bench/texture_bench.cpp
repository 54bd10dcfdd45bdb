// Google Benchmark: filtered image-texture lookups, viscache's MipMap (EWA, trilinear,
// bilinear) against OpenImageIO's TextureSystem on the same image and footprints. Issue 15
// asks which to use; the lookups per second and each one's memory decide (docs/design.md).
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/texture.h>
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <vector>

#include "viscache/scene/mip_map.h"
#include "viscache/util/rng.h"

namespace {

using namespace viscache;

constexpr int kSize = 1024;

std::shared_ptr<const Image> noiseImage() {
    static const auto image = [] {
        auto im = std::make_shared<Image>();
        im->width = im->height = kSize;
        Rng rng(1);
        for (int i = 0; i < kSize * kSize; ++i)
            im->pixels.push_back(Color(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()));
        return std::shared_ptr<const Image>(im);
    }();
    return image;
}

/// A lookup as a camera hit makes one: a point, and a footprint of 1/4 to 16 texels with an
/// anisotropy up to 4 at a random angle.
struct Query {
    Vec2 st, dx, dy;
};
const std::vector<Query>& queries() {
    static const std::vector<Query> q = [] {
        std::vector<Query> out;
        Rng rng(2);
        for (int i = 0; i < 1 << 16; ++i) {
            const float width = std::exp2(-2.0f + 6.0f * rng.nextFloat()) / kSize;
            const float aniso = 1.0f + 3.0f * rng.nextFloat();
            const float angle = 6.2831853f * rng.nextFloat();
            const Vec2 major(std::cos(angle) * width * aniso, std::sin(angle) * width * aniso);
            const Vec2 minor(-std::sin(angle) * width, std::cos(angle) * width);
            out.push_back({rng.next2D(), major, minor});
        }
        return out;
    }();
    return q;
}

void runMipMap(benchmark::State& state, MipFilter filter, bool zeroFootprint) {
    const MipMap mip(noiseImage());
    const auto& q = queries();
    size_t i = 0;
    for (auto _ : state) {
        const Query& k = q[i];
        benchmark::DoNotOptimize(mip.lookup(k.st, zeroFootprint ? Vec2(0, 0) : k.dx,
                                            zeroFootprint ? Vec2(0, 0) : k.dy, WrapMode::Repeat,
                                            filter));
        i = (i + 1) & (q.size() - 1);
    }
    size_t texels = 0;
    for (int l = 0; l < mip.levels(); ++l) texels += mip.level(l).pixels.size();
    state.counters["Lookups/s"] =
        benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["bytes"] = double(texels * sizeof(Color));
}

void BM_MipMapEwa(benchmark::State& state) { runMipMap(state, {false, 8.0f}, false); }
void BM_MipMapTrilinear(benchmark::State& state) { runMipMap(state, {true, 8.0f}, false); }
void BM_MipMapBilinearZeroFootprint(benchmark::State& state) {
    runMipMap(state, {false, 8.0f}, true);
}
BENCHMARK(BM_MipMapEwa);
BENCHMARK(BM_MipMapTrilinear);
BENCHMARK(BM_MipMapBilinearZeroFootprint);

/// OIIO's TextureSystem reads a tiled, MIP-mapped file (maketx's), through its cache.
void runOiio(benchmark::State& state, OIIO::TextureOpt::MipMode mip,
             OIIO::TextureOpt::InterpMode interp) {
    const std::string path =
        (std::filesystem::temp_directory_path() / "viscache_texture_bench.exr").string();
    {
        const auto image = noiseImage();
        OIIO::ImageSpec spec(kSize, kSize, 3, OIIO::TypeDesc::FLOAT);
        OIIO::ImageBuf buf(spec, const_cast<Color*>(image->pixels.data()));
        OIIO::ImageSpec config;
        config.attribute("maketx:filtername", "box");
        if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, buf, path,
                                              config)) {
            state.SkipWithError("make_texture failed");
            return;
        }
    }
    OIIO::TextureSystem* ts = OIIO::TextureSystem::create(false);
    const OIIO::ustring name(path);
    OIIO::TextureSystem::TextureHandle* handle = ts->get_texture_handle(name);
    OIIO::TextureSystem::Perthread* thread = ts->get_perthread_info();
    OIIO::TextureOpt opt;
    opt.mipmode = mip;
    opt.interpmode = interp;
    opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;
    const auto& q = queries();
    size_t i = 0;
    float result[3];
    for (auto _ : state) {
        const Query& k = q[i];
        // OIIO's t runs down the image; the footprint is the same either way up.
        ts->texture(handle, thread, opt, k.st.x, 1 - k.st.y, k.dx.x, -k.dx.y, k.dy.x, -k.dy.y, 3,
                    result);
        benchmark::DoNotOptimize(result);
        i = (i + 1) & (q.size() - 1);
    }
    int64_t memory = 0;
    ts->getattribute("stat:cache_memory_used", OIIO::TypeDesc::INT64, &memory);
    state.counters["Lookups/s"] =
        benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["bytes"] = double(memory);
    OIIO::TextureSystem::destroy(ts);
    std::filesystem::remove(path);
}

void BM_OiioTextureAniso(benchmark::State& state) {
    runOiio(state, OIIO::TextureOpt::MipModeAniso, OIIO::TextureOpt::InterpBilinear);
}
void BM_OiioTextureTrilinear(benchmark::State& state) {
    runOiio(state, OIIO::TextureOpt::MipModeTrilinear, OIIO::TextureOpt::InterpBilinear);
}
BENCHMARK(BM_OiioTextureAniso);
BENCHMARK(BM_OiioTextureTrilinear);

}  // namespace
