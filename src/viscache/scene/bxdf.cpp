#include "viscache/scene/bxdf.h"

namespace viscache {

void Bxdf::evalBatch(Vec3 wo, const DirectionBatch& wi, ColorBatch out) const {
    for (int k = 0; k < wi.count; ++k) {
        const Color f = eval(wo, Vec3(wi.x[k], wi.y[k], wi.z[k]));
        out.r[k] += f.r;
        out.g[k] += f.g;
        out.b[k] += f.b;
    }
}

}  // namespace viscache
