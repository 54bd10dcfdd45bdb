#pragma once
// How an integrator finds the next path vertex and tests light samples: one interface with an
// exact backend (Embree rays) and a cached one (the visibility cache, SPEC 7).

#include <cstddef>

#include "viscache/accel/embree_scene.h"

namespace viscache {

/// One path extension: from point p (geometric normal ng facing the side the path leaves
/// on; zero for the camera) along unit `dir`, after `bounce` bounces (0: the camera ray).
/// Specular bounces do not count: a surface seen in a mirror is where one seen from the
/// camera is (a cache answers and checks its bounces by this count; the image in a mirror
/// is the camera's view too). `specular`: the direction was sampled from a delta lobe. `u`
/// in [0,1) drives any random choice of the backend.
struct ExtensionQuery {
    Vec3 p, ng, dir;
    int bounce;
    bool specular;
    float u;
    /// Length of the segment that reached p where p lies on its true surface (kInfinity for
    /// the camera and for a vertex that a cache placed, SurfaceHit::approximate): a short
    /// one says that p lies in a gap narrower than a cache can resolve.
    float arrival = kInfinity;
};

/// One light sample's visibility test: from p (geometric normal ng on the side the light
/// is sampled from) towards the light in unit direction wi, after `bounce` bounces (not
/// counting specular ones, as ExtensionQuery::bounce).
struct ShadowQuery {
    Vec3 p, ng, wi;
    int bounce;
    float distance;  ///< to the light sample (kInfinity for distant and infinite lights)
    float u;         ///< in [0,1): drives any random choice of the backend
    uint32_t light = kInvalidId;  ///< Scene::lights index of the sampled light
    float arrival = kInfinity;    ///< ExtensionQuery::arrival of the vertex p
};

/// Answers the two geometric queries of a path tracer.
class VisibilityBackend {
public:
    virtual ~VisibilityBackend() = default;
    /// The vertex that the extension q reaches; false when the path escapes.
    virtual bool nextVertex(const ExtensionQuery& q, SurfaceHit* hit) const = 0;
    /// Visibility in [0, 1] of the light sample of `q` (the answer may be a random
    /// estimate, driven by q.u, whose mean is the visibility).
    virtual float lightVisibility(const ShadowQuery& q) const = 0;

    /// nextVertex for `count` queries at once (found[i]: its return value). Backends whose
    /// answers are memory lookups override it to overlap the lookups' cache misses.
    virtual void nextVertices(const ExtensionQuery* queries, size_t count, SurfaceHit* hits,
                              bool* found) const;
    /// lightVisibility for `count` queries at once.
    virtual void lightVisibilities(const ShadowQuery* queries, size_t count,
                                   float* visibility) const;
};

/// Exact answers from Embree.
class ExactVisibility : public VisibilityBackend {
public:
    explicit ExactVisibility(const EmbreeScene& accel) : m_accel(accel) {}
    bool nextVertex(const ExtensionQuery& q, SurfaceHit* hit) const override;
    float lightVisibility(const ShadowQuery& q) const override;
    /// The batch's rays as one stream, their hits completed together.
    void nextVertices(const ExtensionQuery* queries, size_t count, SurfaceHit* hits,
                      bool* found) const override;
    /// The batch's shadow rays as one (incoherent) stream.
    void lightVisibilities(const ShadowQuery* queries, size_t count,
                           float* visibility) const override;

private:
    const EmbreeScene& m_accel;
};

}  // namespace viscache
