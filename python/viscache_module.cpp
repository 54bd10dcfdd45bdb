// The Python module `viscache`: the public C++ API (viscache/api/viscache.h) with numpy
// arrays. Renders release the GIL; Ctrl-C stops a render and raises KeyboardInterrupt;
// errors are raised as RuntimeError with the library's file:line message.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <exception>
#include <future>
#include <optional>
#include <variant>

#include "viscache/api/viscache.h"

namespace py = pybind11;
using namespace viscache::api;

namespace {

/// C-contiguous float32 arrays: numpy converts other dtypes or layouts once, never per element.
using Floats = py::array_t<float, py::array::c_style | py::array::forcecast>;

/// `points` as an (N, 3) array; a ValueError names `what` otherwise.
const float* pointsOf(const Floats& points, const char* what, size_t* count) {
    if (points.ndim() != 2 || points.shape(1) != 3)
        throw py::value_error(std::string(what) + ": expected an array of shape (N, 3)");
    *count = size_t(points.shape(0));
    return points.data();
}

/// The optional normals of `count` points.
const float* normalsOf(const std::optional<Floats>& normals, const char* what, size_t count) {
    if (!normals) return nullptr;
    size_t n = 0;
    const float* data = pointsOf(*normals, what, &n);
    if (n != count) throw py::value_error(std::string(what) + ": one normal per point");
    return data;
}

/// A numpy array over `values` (moved, not copied), owned by the array.
py::array_t<float> adopt(std::vector<float>&& values, std::vector<py::ssize_t> shape) {
    auto* owned = new std::vector<float>(std::move(values));
    py::capsule free(owned, [](void* p) { delete static_cast<std::vector<float>*>(p); });
    return py::array_t<float>(shape, owned->data(), free);
}

/// Pairs of points: the checked arrays and their normals.
struct Pairs {
    const float* a;
    const float* b;
    const float* aN;
    const float* bN;
    size_t count;
};

Pairs pairsOf(const Floats& a, const Floats& b, const std::optional<Floats>& aN,
              const std::optional<Floats>& bN) {
    Pairs p{};
    size_t countB = 0;
    p.a = pointsOf(a, "a", &p.count);
    p.b = pointsOf(b, "b", &countB);
    if (countB != p.count) throw py::value_error("a and b: as many points in each");
    p.aN = normalsOf(aN, "a_normals", p.count);
    p.bN = normalsOf(bN, "b_normals", p.count);
    return p;
}

/// The (N,) answers `ask(pairs, out)` gives for the pairs of a, b and their normals, asked
/// without the GIL.
template <typename Ask>
py::array_t<float> answerPairs(const Floats& a, const Floats& b, const std::optional<Floats>& aN,
                               const std::optional<Floats>& bN, Ask ask) {
    const Pairs p = pairsOf(a, b, aN, bN);
    std::vector<float> out(p.count);
    {
        py::gil_scoped_release release;
        ask(p, out.data());
    }
    return adopt(std::move(out), {py::ssize_t(p.count)});
}

/// Renders on a worker thread while this (Python's) thread waits without the GIL, looking
/// for Ctrl-C every 50 ms: a signal stops the render after its current pass and raises
/// KeyboardInterrupt here.
Image renderInterruptibly(const Scene& scene, RenderOptions options) {
    std::atomic<bool> stop{false};
    options.stop = &stop;
    std::future<Image> result;
    {
        py::gil_scoped_release release;
        result = std::async(std::launch::async, [&] { return render(scene, options); });
        while (result.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
            if (stop) continue;  // KeyboardInterrupt is pending: let it be the error raised
            py::gil_scoped_acquire acquire;
            if (PyErr_CheckSignals() != 0) stop = true;
        }
    }
    // Ctrl-C wins over an error the render ended with after it (raised from `progress`, say).
    if (stop && PyErr_Occurred()) throw py::error_already_set();
    Image image = result.get();  // rethrows the render's error
    return image;
}

}  // namespace

PYBIND11_MODULE(_viscache, m) {
    m.doc() = "viscache: progressive visibility caching for fast indirect illumination";
    m.attr("__version__") = version();
    m.def("simd_target", &simdTarget, "The SIMD target the library's kernels run on.");
    m.def("set_quiet", &setQuiet, py::arg("quiet") = true,
          "Silence (or restore) the library's messages on stderr.");

    py::class_<Scene>(m, "Scene", "A loaded scene with its BVH and camera.")
        .def_property_readonly("width", &Scene::width)
        .def_property_readonly("height", &Scene::height)
        .def_property_readonly("triangles", &Scene::triangles)
        .def_property_readonly("pixel_samples", &Scene::pixelSamples)
        .def_property_readonly("max_depth", &Scene::maxDepth)
        .def_property_readonly("source", &Scene::source);

    auto sceneOptions = [](bool ignoreMissing, int subdivide,
                           std::optional<std::pair<int, int>> resolution) {
        SceneOptions o;
        o.ignoreMissing = ignoreMissing;
        o.subdivide = subdivide;
        if (resolution) std::tie(o.width, o.height) = *resolution;
        return o;
    };
    m.def(
        "load_scene",
        [sceneOptions](const std::string& path, bool ignoreMissing, int subdivide,
                       std::optional<std::pair<int, int>> resolution) {
            py::gil_scoped_release release;
            return Scene::load(path, sceneOptions(ignoreMissing, subdivide, resolution));
        },
        py::arg("path"), py::arg("ignore_missing") = false, py::arg("subdivide") = 0,
        py::arg("resolution") = py::none(),
        "Load a pbrt-v3 scene or mesh file; resolution=(width, height) overrides the scene's.");
    m.def(
        "cornell_box",
        [sceneOptions](std::optional<std::pair<int, int>> resolution) {
            return Scene::cornellBox(sceneOptions(false, 0, resolution));
        },
        py::arg("resolution") = py::none(), "The built-in Cornell box.");

    py::class_<Cache>(m, "Cache", "A visibility cache built for one scene.")
        .def_static(
            "build",
            [](const Scene& scene, uint32_t records, int mapResolution, float alpha,
               uint64_t seed) {
                CacheOptions o{records, mapResolution, alpha, seed};
                py::gil_scoped_release release;
                return Cache::build(scene, o);
            },
            py::arg("scene"), py::arg("records") = 4000, py::arg("map_resolution") = 128,
            py::arg("alpha") = 0.5f, py::arg("seed") = 1,
            "Place the records from the scene camera's paths and render their maps.")
        .def_static(
            "load",
            [](const std::string& path, const Scene& scene) {
                py::gil_scoped_release release;
                return Cache::load(path, scene);
            },
            py::arg("path"), py::arg("scene"), "Read a cache file written for `scene`.")
        .def(
            "refine",
            [](Cache& c, int steps) {
                py::gil_scoped_release release;
                c.refine(steps);
            },
            py::arg("steps"), "Run progressive refinement steps.")
        .def(
            "save",
            [](const Cache& c, const std::string& path) {
                py::gil_scoped_release release;
                c.save(path);
            },
            py::arg("path"))
        .def_property_readonly("records", &Cache::records)
        .def_property_readonly("bytes", &Cache::bytes)
        .def_property_readonly("map_resolution", &Cache::mapResolution);

    m.def(
        "visibility",
        [](const Cache& cache, const Floats& a, const Floats& b, std::optional<Floats> aN,
           std::optional<Floats> bN) {
            return answerPairs(a, b, aN, bN, [&](const Pairs& p, float* out) {
                cache.visibility(p.a, p.b, p.count, out, p.aN, p.bN);
            });
        },
        py::arg("cache"), py::arg("a"), py::arg("b"), py::arg("a_normals") = py::none(),
        py::arg("b_normals") = py::none(),
        "Cached visibility in [0, 1] between points a[i] and b[i] ((N, 3) arrays); -1 where no "
        "record captures the pair.");
    m.def(
        "exact_visibility",
        [](const Scene& scene, const Floats& a, const Floats& b, std::optional<Floats> aN,
           std::optional<Floats> bN) {
            return answerPairs(a, b, aN, bN, [&](const Pairs& p, float* out) {
                exactVisibility(scene, p.a, p.b, p.count, out, p.aN, p.bN);
            });
        },
        py::arg("scene"), py::arg("a"), py::arg("b"), py::arg("a_normals") = py::none(),
        py::arg("b_normals") = py::none(), "Embree's exact answer (1 or 0) for each pair.");
    m.def(
        "camera_path_points",
        [](const Scene& scene, size_t count, uint64_t seed) {
            SurfacePoints s;
            {
                py::gil_scoped_release release;
                s = cameraPathPoints(scene, count, seed);
            }
            const auto n = py::ssize_t(s.size());
            return py::make_tuple(adopt(std::move(s.points), {n, 3}),
                                  adopt(std::move(s.normals), {n, 3}));
        },
        py::arg("scene"), py::arg("count"), py::arg("seed") = 0,
        "(points, normals): vertices of camera paths, each an (N, 3) float32 array.");

    m.def(
        "write_image",
        [](const std::string& path, const Floats& image) {
            if (image.ndim() != 3 || image.shape(2) != 3)
                throw py::value_error("image: expected an array of shape (height, width, 3)");
            py::gil_scoped_release release;
            writeImage(path, int(image.shape(1)), int(image.shape(0)), image.data());
        },
        py::arg("path"), py::arg("image"),
        "Write a (height, width, 3) image: EXR keeps the floats, PNG gets the sRGB curve.");
    m.def(
        "render",
        [](std::optional<Scene> scene, const std::string& integrator, int spp, double time,
           std::optional<std::pair<int, int>> resolution, uint64_t seed, int maxDepth, int threads,
           Cache* cache, int cacheFromBounce, int refineSteps, const std::string& irVisibility,
           int vpls, std::variant<int, std::string> split,
           std::function<void(int, int, double)> progress) {
            if (!scene) scene = Scene::cornellBox();
            RenderOptions o;
            o.integrator = integrator;
            o.spp = spp;
            o.timeLimit = time;
            o.seed = seed;
            o.maxDepth = maxDepth;
            o.threads = threads;
            if (resolution) std::tie(o.width, o.height) = *resolution;
            o.cache = cache;
            o.cacheFromBounce = cacheFromBounce;
            o.refineSteps = refineSteps;
            o.irVisibility = irVisibility;
            o.vpls = vpls;
            if (const auto* name = std::get_if<std::string>(&split)) {
                if (*name != "auto")
                    throw py::value_error("split: expected a count from 1 to 64 or \"auto\", "
                                          "got \"" + *name + "\"");
                o.split = RenderOptions::kAutoSplit;
            } else {
                o.split = std::get<int>(split);
            }
            if (progress) {
                o.progress = [progress](const RenderProgress& p) {
                    py::gil_scoped_acquire acquire;
                    progress(p.passes, p.totalPasses, p.seconds);
                };
            }
            Image image = renderInterruptibly(*scene, o);
            return adopt(std::move(image.rgb), {image.height, image.width, 3});
        },
        py::arg("scene") = py::none(), py::arg("integrator") = "path", py::arg("spp") = 0,
        py::arg("time") = 0.0, py::arg("resolution") = py::none(), py::arg("seed") = 0,
        py::arg("max_depth") = -1, py::arg("threads") = 0, py::arg("cache") = py::none(),
        py::arg("cache_from_bounce") = 2, py::arg("refine_steps") = -1,
        py::arg("ir_visibility") = "exact", py::arg("vpls") = 500, py::arg("split") = 0,
        py::arg("progress") = py::none(),
        "Render an image as a (height, width, 3) float32 array of linear RGB. scene=None: the "
        "built-in Cornell box. resolution=(width, height): None for the scene's. spp=0: the "
        "scene's; time: seconds instead. split: continuations per path, or \"auto\" (chosen as "
        "it renders; 0: cache-path \"auto\", path 1). progress(passes, total, seconds) is called "
        "after each pass.");
}
