#pragma once
// Diffuse area light over the triangles of an emissive mesh (pbrt "AreaLightSource diffuse").

#include <vector>

#include "viscache/scene/light.h"
#include "viscache/scene/mesh.h"
#include "viscache/util/distribution.h"

namespace viscache {

/// One light for all triangles of a mesh: a triangle is chosen by area, then a uniform point
/// on it, so the area density is 1 / totalArea everywhere on the mesh.
///
/// Emitting side of triangle i (pbrt-v3's rule): the geometric normal
/// ng = normalize(cross(p1 - p0, p2 - p0)); with per-vertex normals, flipped where it
/// disagrees with the average of the triangle's three vertex normals (mesh.flipNormals is then
/// ignored, as pbrt-v3 ignores ReverseOrientation for meshes with normals); without them,
/// flipped if mesh.flipNormals. twoSidedEmission emits on both sides.
class AreaLight : public Light {
public:
    /// Copies the triangles of `mesh` (the mesh may move or die afterwards).
    explicit AreaLight(const TriangleMesh& mesh);

    /// Uniform point by area; Li = 0 when `p` is behind a one-sided emitter (the sample is
    /// still returned, with its pdf); nullopt only for degenerate cases (no area, p on the
    /// light, grazing direction).
    std::optional<LightSample> sampleLi(Vec3 p, Vec2 u) const override;
    /// dist^2 / (|cos| * totalArea) with dist = |lightP - p|, cos between wi and lightN (either
    /// orientation of lightN; it need not be unit). The same for both sides.
    float pdfLi(Vec3 p, Vec3 wi, Vec3 lightP, Vec3 lightN) const override;
    /// Mesh-wide orientation rule: exact only when all triangles share one orientation (see
    /// emittedAt). `n` is the unflipped geometric normal.
    Color emitted(Vec3 n, Vec3 w) const override;
    /// L if `w` leaves the emitting side of triangle `primId` (0 otherwise); `ngUnflipped`
    /// is the hit's geometric normal from the winding. An out-of-range primId falls back to
    /// emitted().
    Color emittedAt(uint32_t primId, Vec3 ngUnflipped, Vec3 w) const override;
    /// A uniform point by area and a cosine-weighted direction on its emitting side (either
    /// side with probability 1/2 when two-sided): weight L * area * pi (doubled two-sided).
    std::optional<EmissionSample> sampleLe(Vec2 uPos, Vec2 uDir) const override;
    bool isDelta() const override { return false; }
    /// pbrt-v3: luminance(L) * totalArea * pi, doubled when two-sided.
    float power() const override;
    std::string typeName() const override { return "area"; }

    /// Total area of the mesh.
    float area() const { return m_area; }
    /// Number of triangles (including degenerate ones, which are never sampled).
    size_t triangleCount() const { return m_triangles.size(); }
    /// Unit normal of triangle `i` on its emitting side (the front side when two-sided).
    Vec3 emittingNormal(size_t i) const { return m_triangles[i].n; }
    /// Radiance L.
    Color radiance() const { return m_L; }

    /// One triangle as the light keeps it.
    struct Triangle {
        Vec3 p0, p1, p2;
        Vec3 n;              ///< unit normal of the emitting side
        bool flipped;        ///< n = -normalize(cross(p1 - p0, p2 - p0))
    };

private:
    /// A point uniform by area (a triangle picked by area with u.x, reused, then a point in
    /// it), and the triangle it lies on: what sampleLi and sampleLe both start from.
    Vec3 samplePoint(Vec2 u, const Triangle** triangle) const;
    bool emitsTowards(Vec3 orientedN, Vec3 w) const {
        return m_twoSided || dot(orientedN, w) > 0;
    }

    std::vector<Triangle> m_triangles;
    Distribution1D m_byArea;
    float m_area = 0;
    Color m_L;
    bool m_twoSided;
    bool m_defaultFlip;  ///< used by emitted(): the orientation shared by most triangles
};

}  // namespace viscache
