#include "viscache/scene/lights/area_light.h"

#include "viscache/scene/lights/light_common.h"
#include "viscache/util/frame.h"
#include "viscache/util/sampling.h"

namespace viscache {

namespace {

std::vector<AreaLight::Triangle> copyTriangles(const TriangleMesh& mesh) {
    std::vector<AreaLight::Triangle> tris;
    tris.reserve(mesh.triangleCount());
    bool hasNormals = !mesh.normals.empty() && mesh.normals.size() == mesh.positions.size();
    for (size_t t = 0; t < mesh.triangleCount(); ++t) {
        uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1], i2 = mesh.indices[3 * t + 2];
        AreaLight::Triangle tri{mesh.positions[i0], mesh.positions[i1], mesh.positions[i2],
                                Vec3(0, 0, 1), false};
        Vec3 c = cross(tri.p1 - tri.p0, tri.p2 - tri.p0);
        float len = length(c);
        Vec3 ng = len > 0 && std::isfinite(len) ? c / len : Vec3(0, 0, 1);
        if (hasNormals) {
            // pbrt-v3 orients the light's normal by the shading normal when there is one.
            Vec3 avg = mesh.normals[i0] + mesh.normals[i1] + mesh.normals[i2];
            tri.flipped = dot(ng, avg) < 0;
        } else {
            tri.flipped = mesh.flipNormals;
        }
        tri.n = tri.flipped ? -ng : ng;
        tris.push_back(tri);
    }
    return tris;
}

std::vector<float> triangleAreas(const std::vector<AreaLight::Triangle>& tris) {
    std::vector<float> areas;
    areas.reserve(tris.size());
    for (const auto& t : tris) {
        float a = 0.5f * length(cross(t.p1 - t.p0, t.p2 - t.p0));
        areas.push_back(std::isfinite(a) ? a : 0.0f);
    }
    return areas;
}

}  // namespace

AreaLight::AreaLight(const TriangleMesh& mesh)
    : m_triangles(copyTriangles(mesh)),
      m_byArea(triangleAreas(m_triangles)),
      m_L(mesh.emission),
      m_twoSided(mesh.twoSidedEmission) {
    double total = 0;
    size_t flipped = 0;
    for (size_t i = 0; i < m_triangles.size(); ++i) {
        total += double(m_byArea.func(i));
        flipped += m_triangles[i].flipped ? 1 : 0;
    }
    m_area = float(total);
    m_defaultFlip = m_triangles.empty() ? mesh.flipNormals : 2 * flipped > m_triangles.size();
}

Vec3 AreaLight::samplePoint(Vec2 u, const Triangle** triangle) const {
    float uTri = 0;
    const Triangle& t = m_triangles[m_byArea.sampleDiscrete(u.x, nullptr, &uTri)];
    Vec2 b = sampleUniformTriangle(Vec2(uTri, u.y));
    *triangle = &t;
    return t.p0 * b.x + t.p1 * b.y + t.p2 * (1.0f - b.x - b.y);
}

std::optional<LightSample> AreaLight::sampleLi(Vec3 p, Vec2 u) const {
    if (!(m_area > 0)) return std::nullopt;
    const Triangle* tri = nullptr;
    const Vec3 x = samplePoint(u, &tri);
    const Triangle& t = *tri;
    std::optional<LightSample> s = detail::sampleTowards(p, x);
    if (!s) return std::nullopt;
    float cosLight = dot(t.n, -s->wi);
    if (cosLight == 0) return std::nullopt;  // grazing: the solid-angle pdf is infinite
    s->pdf = s->distance * s->distance / (std::abs(cosLight) * m_area);
    s->Li = emitsTowards(t.n, -s->wi) ? m_L : Color();
    s->delta = false;
    return s;
}

float AreaLight::pdfLi(Vec3 p, Vec3 wi, Vec3 lightP, Vec3 lightN) const {
    if (!(m_area > 0)) return 0.0f;
    float nLen = length(lightN);
    if (!(nLen > 0)) return 0.0f;
    float cosLight = absDot(lightN, wi) / nLen;
    if (!(cosLight > 0)) return 0.0f;
    return lengthSquared(lightP - p) / (cosLight * m_area);
}

Color AreaLight::emitted(Vec3 n, Vec3 w) const {
    return emitsTowards(m_defaultFlip ? -n : n, w) ? m_L : Color();
}

Color AreaLight::emittedAt(uint32_t primId, Vec3 ngUnflipped, Vec3 w) const {
    if (primId >= m_triangles.size()) return emitted(ngUnflipped, w);
    Vec3 n = m_triangles[primId].flipped ? -ngUnflipped : ngUnflipped;
    return emitsTowards(n, w) ? m_L : Color();
}

std::optional<EmissionSample> AreaLight::sampleLe(Vec2 uPos, Vec2 uDir) const {
    if (!(m_area > 0)) return std::nullopt;
    const Triangle* t = nullptr;
    const Vec3 origin = samplePoint(uPos, &t);
    Vec3 n = t->n;
    float sidePdf = 1.0f;
    if (m_twoSided) {
        // Reuse uDir.x for the side: the halves of [0,1) each cover the hemisphere.
        sidePdf = 0.5f;
        if (uDir.x < 0.5f) {
            n = -n;
            uDir.x *= 2.0f;
        } else {
            uDir.x = std::min(2.0f * uDir.x - 1.0f, kOneMinusEpsilon);
        }
    }
    Vec3 local = sampleCosineHemisphere(uDir);
    if (!(local.z > 0)) return std::nullopt;
    EmissionSample s;
    s.origin = origin;
    s.dir = Frame::fromNormal(n).toWorld(local);
    s.pdfPos = 1.0f / m_area;
    s.pdfDir = sidePdf * cosineHemispherePdf(local.z);
    // L cos / (pdfPos * pdfDir) = L * area * pi / sidePdf.
    s.weight = m_L * (local.z / (s.pdfPos * s.pdfDir));
    return s;
}

float AreaLight::power() const {
    return m_L.luminance() * m_area * kPi * (m_twoSided ? 2.0f : 1.0f);
}

}  // namespace viscache
