#include "viscache/render/progressive.h"

#include <gtest/gtest.h>

#include "viscache/accel/embree_scene.h"
#include "viscache/render/film.h"
#include "viscache/render/instant_radiosity.h"
#include "viscache/render/path_tracer.h"
#include "viscache/scene/default_scenes.h"

namespace viscache {
namespace {

/// `calls` renders of `perCall` passes each into one film, numbered on from the passes done.
Film renderInCalls(Integrator& integrator, int size, int calls, int perCall) {
    Film film(size, size);
    for (int c = 0; c < calls; ++c) {
        ProgressiveSettings ps;
        ps.maxPasses = perCall;
        ps.firstPass = c * perCall;
        ps.seed = 21;
        ps.showProgress = false;
        EXPECT_EQ(renderProgressive(integrator, film, ps).passes, perCall);
    }
    return film;
}

void expectSameFilms(const Film& a, const Film& b) {
    ASSERT_EQ(a.samplesPerPixel(), b.samplesPerPixel());
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            ASSERT_EQ(a.pixel(x, y), b.pixel(x, y)) << x << "," << y;
}

/// The Cornell box at 16 x 16 pixels with a path tracer.
class Progressive : public ::testing::Test {
protected:
    static constexpr int size = 16;
    Scene scene = makeCornellBox();
    EmbreeScene accel{scene};
    PerspectiveCamera camera{scene.camera, size, size};
    PathTracer path{accel, camera, PathTracerSettings{}};
};

// `compare` renders its methods in turns of one pass: continuing a render pass by pass must
// give the image of one render of all passes, for per-sample and frame integrators alike.
TEST_F(Progressive, ARenderContinuedPassByPassEqualsOneRender) {
    expectSameFilms(renderInCalls(path, size, 1, 6), renderInCalls(path, size, 6, 1));

    InstantRadiositySettings is;
    is.vplPaths = 32;
    InstantRadiosity one(accel, camera, is, nullptr, 5), many(accel, camera, is, nullptr, 5);
    expectSameFilms(renderInCalls(one, size, 1, 4), renderInCalls(many, size, 2, 2));
}

// Without firstPass every call would repeat pass 0's samples: the continued image would be
// the first pass's, not an average of independent ones.
TEST_F(Progressive, ContinuedPassesDrawNewSamples) {
    Film once = renderInCalls(path, size, 1, 1), twice = renderInCalls(path, size, 2, 1);
    int differ = 0;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) differ += !(once.pixel(x, y) == twice.pixel(x, y));
    EXPECT_GT(differ, size * size / 2);
}

}  // namespace
}  // namespace viscache
