#include "viscache/render/render_metadata.h"

#include <fmt/format.h>

namespace viscache {

ImageMetadata renderMetadata(const Scene& scene, const Film& film,
                             const RenderDescription& render) {
    const PixelFilterDesc& filter = film.filter().desc();
    return {
        {"viscache:integrator", render.integrator},
        {"viscache:scene", scene.source},
        {"viscache:spp", std::to_string(film.samplesPerPixel())},
        {"viscache:passes", std::to_string(render.passes)},
        {"viscache:render_time_s", fmt::format("{:.3f}", render.seconds)},
        {"viscache:seed", std::to_string(render.seed)},
        {"viscache:max_depth", std::to_string(render.maxDepth)},
        {"viscache:filter", fmt::format("{} {}x{} {}", toString(filter.type), filter.radius.x,
                                        filter.radius.y, toString(film.sampling()))},
        {"viscache:sampler", render.sampler.name},
        {"viscache:interrupted", render.interrupted ? "true" : "false"},
        {"viscache:ranks", std::to_string(render.ranks)},
    };
}

}  // namespace viscache
