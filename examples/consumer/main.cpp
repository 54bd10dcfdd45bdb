// The example of docs/api.md: load a scene, build a cache and save it, ask it and Embree
// about point pairs, and render an image with a progress callback and a stop flag.
//   consumer [SCENE] [OUT_DIR]   (no scene: the built-in Cornell box)
// Writes OUT_DIR/cache.vcache and OUT_DIR/visibility.txt (per pair: a, b, their normals, the
// cached and the exact answer).
#include <viscache/api/viscache.h>

#include <atomic>
#include <cstdio>
#include <exception>
#include <fstream>
#include <limits>
#include <string>

int main(int argc, char** argv) {
    namespace vc = viscache::api;
    const std::string scenePath = argc > 1 ? argv[1] : "";
    const std::string outDir = argc > 2 ? argv[2] : ".";
    try {
        vc::setQuiet(true);
        vc::SceneOptions sceneOptions;
        sceneOptions.width = 64;
        sceneOptions.height = 64;
        const vc::Scene scene = scenePath.empty() ? vc::Scene::cornellBox(sceneOptions)
                                                  : vc::Scene::load(scenePath, sceneOptions);
        std::printf("viscache %s (%s): %s, %zu triangles, %dx%d\n", vc::version().c_str(),
                    vc::simdTarget().c_str(), scene.source().c_str(), scene.triangles(),
                    scene.width(), scene.height());

        // A small cache, refined a little, saved and read back.
        vc::CacheOptions cacheOptions;
        cacheOptions.records = 300;
        cacheOptions.mapResolution = 64;
        vc::Cache built = vc::Cache::build(scene, cacheOptions);
        built.refine(20);
        built.save(outDir + "/cache.vcache");
        vc::Cache cache = vc::Cache::load(outDir + "/cache.vcache", scene);
        std::printf("cache: %zu records, %zu bytes\n", cache.records(), cache.bytes());

        // Visibility between pairs of points the camera's paths reach, batched.
        const vc::SurfacePoints points = vc::cameraPathPoints(scene, 2000, 7);
        const size_t pairs = points.size() / 2;
        const float* a = points.points.data();
        const float* b = a + 3 * pairs;
        const float* aN = points.normals.data();
        const float* bN = aN + 3 * pairs;
        std::vector<float> cached(pairs), exact(pairs);
        cache.visibility(a, b, pairs, cached.data(), aN, bN);
        vc::exactVisibility(scene, a, b, pairs, exact.data(), aN, bN);
        std::ofstream table(outDir + "/visibility.txt");
        table.precision(std::numeric_limits<float>::max_digits10);  // the floats exactly
        size_t agree = 0;
        for (size_t i = 0; i < pairs; ++i) {
            agree += (cached[i] < 0 || cached[i] >= 0.5f) == (exact[i] > 0.5f);
            for (const float* v : {a, b, aN, bN})
                table << v[3 * i] << ' ' << v[3 * i + 1] << ' ' << v[3 * i + 2] << ' ';
            table << cached[i] << ' ' << exact[i] << '\n';
        }
        std::printf("visibility: %zu pairs, %.1f%% agree with exact rays\n", pairs,
                    100.0 * double(agree) / double(pairs));

        // A render with each integrator, reporting progress; the stop flag could end it early.
        std::atomic<bool> stop{false};
        for (const char* integrator : {"path", "cache-path", "ir"}) {
            vc::RenderOptions options;
            options.integrator = integrator;
            options.spp = 8;
            options.cache = &cache;
            options.stop = &stop;
            int reports = 0;
            options.progress = [&](const vc::RenderProgress&) { ++reports; };
            const vc::Image image = vc::render(scene, options);
            double sum = 0;
            for (float v : image.rgb) sum += v;
            std::printf("%s: %dx%d, %d spp in %.3f s, mean %.4f, %d progress reports\n", integrator,
                        image.width, image.height, image.spp, image.seconds,
                        sum / double(image.rgb.size()), reports);
            if (image.spp != 8 || reports != 8 || !(sum > 0)) return 1;
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "consumer: %s\n", e.what());
        return 1;
    }
    return 0;
}
