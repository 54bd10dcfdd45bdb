#pragma once
// What an image file says about the render that made it (EXR header attributes, `viscache:*`),
// written alike by `viscache render` and `viscache view`.

#include <cstdint>
#include <string>

#include "viscache/render/film.h"
#include "viscache/scene/sampler.h"
#include "viscache/scene/scene.h"

namespace viscache {

/// How an image was rendered, for its header.
struct RenderDescription {
    std::string integrator;  ///< Integrator::name()
    int passes = 0;          ///< passes that made the image
    double seconds = 0;      ///< their wall time
    uint64_t seed = 0;
    int maxDepth = 0;
    SamplerDesc sampler;
    bool interrupted = false;
    int ranks = 1;  ///< processes of an MPI job that rendered it
};

/// The `viscache:*` attributes of an image of `film` rendered from `scene` as `render` says.
ImageMetadata renderMetadata(const Scene& scene, const Film& film, const RenderDescription& render);

}  // namespace viscache
