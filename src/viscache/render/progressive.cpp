#include "viscache/render/progressive.h"

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "viscache/util/error.h"
#include "viscache/util/progress.h"

namespace viscache {

RenderStats renderProgressive(Integrator& integrator, Film& film,
                              const ProgressiveSettings& settings,
                              const std::atomic<bool>* stop) {
    if (settings.maxPasses <= 0 && settings.timeLimit <= 0 && !settings.nextPass)
        throw Error("progressive render needs a sample count or a time limit");
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };

    RenderStats stats;
    std::atomic<uint64_t> nonFinite{0};
    const int width = film.width(), height = film.height();
    const int tile = std::max(1, settings.tileSize);
    ProgressBar progress(integrator.name(), settings.maxPasses, settings.timeLimit,
                         settings.showProgress);
    double lastPassSeconds = 0.0;

    for (int done = 0; settings.maxPasses <= 0 || done < settings.maxPasses; ++done) {
        if (stop && stop->load()) {
            stats.interrupted = true;
            break;
        }
        // Equal-time comparisons must not overrun: a pass predicted to end past the limit is
        // not started (the first pass always runs, so there is an image).
        if (settings.timeLimit > 0 && done > 0 && elapsed() + lastPassSeconds > settings.timeLimit)
            break;
        // Taken only now: a pass taken from a shared counter is always rendered.
        const int pass = settings.nextPass ? settings.nextPass() : settings.firstPass + done;
        if (pass < 0) break;
        const double passStart = elapsed();
        if (settings.beforePass) settings.beforePass(pass, film);
        integrator.beginPass(pass);
        if (!integrator.renderPass(pass, settings.seed, film, nonFinite)) {
            tbb::parallel_for(
                tbb::blocked_range2d<int>(0, height, tile, 0, width, tile),
                [&](const tbb::blocked_range2d<int>& r) {
                    if (settings.abandon && settings.abandon->load(std::memory_order_relaxed))
                        return;
                    // The tile's samples go to the integrator as one batch; the arrays
                    // live on the thread, so tiles after the first allocate nothing.
                    static thread_local std::vector<Vec2> raster;
                    static thread_local std::vector<Film::SamplePoint> points;
                    static thread_local std::vector<Rng> rngs;
                    static thread_local std::vector<Color> colors;
                    raster.clear();
                    points.clear();
                    rngs.clear();
                    for (int y = r.rows().begin(); y < r.rows().end(); ++y)
                        for (int x = r.cols().begin(); x < r.cols().end(); ++x) {
                            // Seeded per (seed, pixel, pass): independent of the thread schedule.
                            rngs.push_back(pixelStream(settings.sampler, settings.seed,
                                                       uint64_t(y) * width + x, uint32_t(pass)));
                            points.push_back(film.samplePoint(x, y, rngs.back().next2D()));
                            raster.push_back(points.back().raster);
                        }
                    colors.resize(raster.size());
                    integrator.sampleBatch(raster.data(), raster.size(), rngs.data(), colors.data());
                    size_t i = 0;
                    for (int y = r.rows().begin(); y < r.rows().end(); ++y)
                        for (int x = r.cols().begin(); x < r.cols().end(); ++x, ++i) {
                            Color c = colors[i];
                            if (!c.isFinite()) {
                                nonFinite.fetch_add(1, std::memory_order_relaxed);
                                c = Color();
                            }
                            film.addSample(x, y, points[i], c);
                        }
                });
        }
        if (settings.abandon && settings.abandon->load()) {
            integrator.endPass(pass);
            stats.abandoned = true;
            break;
        }
        film.finishPass();
        integrator.endPass(pass);
        lastPassSeconds = elapsed() - passStart;
        stats.passes = done + 1;
        double t = elapsed();
        progress.update(stats.passes, t, double(stats.passes) * width * height / t, "samples");
    }
    progress.finish();
    stats.seconds = elapsed();
    stats.nonFinite = nonFinite.load();
    return stats;
}

bool renderPreview(const Integrator& integrator, int width, int height, int block, uint64_t seed,
                   Image* image, const std::atomic<bool>* abandon) {
    image->width = width;
    image->height = height;
    image->pixels.assign(size_t(width) * height, Color());
    const int bw = (width + block - 1) / block, bh = (height + block - 1) / block;
    // The preview's own streams: seeded apart from every pass's (the top bit of the pass).
    const SamplerDesc random{SamplerType::kRandom, "random"};
    tbb::parallel_for(tbb::blocked_range2d<int>(0, bh, 8, 0, bw, 8), [&](const tbb::blocked_range2d<int>& r) {
        if (abandon && abandon->load(std::memory_order_relaxed)) return;
        std::vector<Vec2> raster;
        std::vector<Rng> rngs;
        for (int by = r.rows().begin(); by < r.rows().end(); ++by)
            for (int bx = r.cols().begin(); bx < r.cols().end(); ++bx) {
                rngs.push_back(pixelStream(random, seed, uint64_t(by) * bw + bx, 0x80000000u));
                const Vec2 u = rngs.back().next2D();
                raster.push_back(Vec2(std::min(float(bx * block) + u.x * float(block), float(width) - 0.5f),
                                      std::min(float(by * block) + u.y * float(block), float(height) - 0.5f)));
            }
        std::vector<Color> colors(raster.size());
        integrator.sampleBatch(raster.data(), raster.size(), rngs.data(), colors.data());
        size_t i = 0;
        for (int by = r.rows().begin(); by < r.rows().end(); ++by)
            for (int bx = r.cols().begin(); bx < r.cols().end(); ++bx, ++i) {
                const Color c = colors[i].isFinite() ? colors[i] : Color();
                for (int y = by * block; y < std::min(height, (by + 1) * block); ++y)
                    for (int x = bx * block; x < std::min(width, (bx + 1) * block); ++x)
                        image->at(x, y) = c;
            }
    });
    return !(abandon && abandon->load());
}

}  // namespace viscache
