#include "viscache/analysis/cache_view.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "viscache/cache/importance.h"
#include "viscache/cache/refinement.h"
#include "viscache/scene/default_scenes.h"

namespace viscache {
namespace {

struct CornellView {
    Scene scene = makeCornellBox();
    EmbreeScene accel{scene};
    PerspectiveCamera camera{scene.camera, 48, 40};
    VisibilityCache cache{[] {
        CacheConfig c;
        c.capacity = 60;
        c.mapResolution = 16;
        return c;
    }()};
    CornellView() {
        CacheRefiner(accel, cache, 2).build(camera);
        updateImportance(cache);
    }
};

/// The live record nearest to p, by brute force (not the cache's k-d tree).
uint32_t nearestByHand(const VisibilityCache& cache, Vec3 p) {
    uint32_t best = kInvalidId;
    float bestD = kInfinity;
    for (uint32_t s : cache.liveSlots())
        if (float d = lengthSquared(cache.record(s).p - p); d < bestD) {
            bestD = d;
            best = s;
        }
    return best;
}

TEST(CacheView, PixelsTakeTheirNearestRecordsRankAndRecordsAreDots) {
    CornellView v;
    const PrimaryHits hits = tracePrimaryHits(v.accel, v.camera);
    const std::vector<uint8_t> rgba =
        recordOverlay(v.cache, hits, v.camera, RecordValue::kImportance);
    ASSERT_EQ(rgba.size(), size_t(4) * 48 * 40);
    std::vector<uint32_t> order = v.cache.liveSlots();
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
        return v.cache.record(a).gamma < v.cache.record(b).gamma;
    });
    int checked = 0, dots = 0, escaped = 0;
    for (size_t i = 0; i < hits.points.size(); ++i) {
        const uint8_t* px = &rgba[4 * i];
        if (px[0] == 255 && px[1] == 255 && px[2] == 255 && px[3] == 255) {
            ++dots;  // a dot's 3 x 3 pixels may reach past the surface's silhouette
            continue;
        }
        if (hits.distances[i] == kInfinity) {
            EXPECT_EQ(px[3], 0);
            ++escaped;
            continue;
        }
        EXPECT_EQ(px[3], 255);
        const uint32_t slot = nearestByHand(v.cache, hits.points[i]);
        const size_t rank = size_t(std::find(order.begin(), order.end(), slot) - order.begin());
        const Vec3 expected = colourRamp(float(rank) / float(order.size() - 1));
        EXPECT_NEAR(px[0], expected.x * 255.0f, 1.0f);
        EXPECT_NEAR(px[1], expected.y * 255.0f, 1.0f);
        EXPECT_NEAR(px[2], expected.z * 255.0f, 1.0f);
        ++checked;
    }
    EXPECT_GT(checked, 500);
    EXPECT_GT(dots, 9);     // records are on the surfaces the camera sees
    EXPECT_GT(escaped, 0);  // the box is open towards the camera
}

TEST(CacheView, DistanceMapIsOpaqueInsideTheDiscOnly) {
    CornellView v;
    const uint32_t slot = v.cache.liveSlots().front();
    const std::vector<uint8_t> rgba = distanceMapImage(v.cache, slot);
    const int R = 16;
    ASSERT_EQ(rgba.size(), size_t(4) * R * R);
    for (int iy = 0; iy < R; ++iy)
        for (int ix = 0; ix < R; ++ix)
            EXPECT_EQ(rgba[4 * (size_t(iy) * R + ix) + 3],
                      v.cache.layout().index(ix, iy) >= 0 ? 255 : 0);
}

TEST(CacheView, ColourRampRunsFromDarkToBright) {
    auto luminance = [](Vec3 c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; };
    float last = -1;
    for (int i = 0; i <= 16; ++i) {
        const float l = luminance(colourRamp(float(i) / 16.0f));
        EXPECT_GT(l, last);
        last = l;
    }
}

}  // namespace
}  // namespace viscache
