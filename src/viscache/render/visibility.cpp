#include "viscache/render/visibility.h"

namespace viscache {

bool ExactVisibility::nextVertex(Vec3 p, Vec3 ng, Vec3 dir, int, bool, float,
                                 SurfaceHit* hit) const {
    return m_accel.intersect(Ray{m_accel.offsetOrigin(p, ng, dir), dir}, hit);
}

float ExactVisibility::lightVisibility(Vec3 p, Vec3 ng, int, Vec3 wi, float distance) const {
    Ray shadow{m_accel.offsetOrigin(p, ng, wi), wi, 0.0f,
               distance * (1.0f - 1e-4f) - m_accel.epsilon()};
    return m_accel.occluded(shadow) ? 0.0f : 1.0f;
}

}  // namespace viscache
