#pragma once
// A path vertex's material as the path tracer shades it, and the round's BSDF values asked
// of many such vertices at once (in lanes where their lobes have kernels, mix_lanes.h).

#include <cstdint>
#include <optional>
#include <vector>

#include "viscache/render/shading_side.h"
#include "viscache/scene/lobe_mix.h"
#include "viscache/scene/material.h"
#include "viscache/scene/mix_lanes.h"
#include "viscache/scene/tex_coord.h"
#include "viscache/util/frame.h"

namespace viscache {

/// The side a vertex is seen from and its BSDF, built once. A material made of lobes
/// evaluates its textures (a filtered lookup each at the camera's hits) here, not in every
/// eval, pdf and sample. The same numbers: LobeMaterial builds this mix for each.
class VertexShading {
public:
    VertexShading(const Material& material, const TexCoord& uv, Vec3 ng, Vec3 ns, Vec3 wo)
        : m_material(material),
          m_uv(uv),
          m_side(shadingSide(material, ng, ns, wo)),
          m_wo(m_side.frame.toLocal(wo)),
          m_mix(!material.isTransmissive()),
          m_built(material.lobes(uv, m_wo, &m_mix)),
          m_signature(m_built ? m_mix.laneSignature() : 0) {}

    /// The shading frame (its normal on the side the path arrived from, opaque materials).
    const Frame& frame() const { return m_side.frame; }
    Vec3 ng() const { return m_side.ng; }  ///< on the side the path arrived from (opaque)
    bool transmissive() const { return m_material.isTransmissive(); }
    /// The BSDF towards wiLocal (the local frame), the cosine not included.
    Color eval(Vec3 wiLocal) const {
        return m_built ? m_mix.eval(m_wo, wiLocal) : m_material.eval(m_uv, m_wo, wiLocal);
    }
    /// The solid-angle density with which sample() draws wiLocal.
    float pdf(Vec3 wiLocal) const {
        return m_built ? m_mix.pdf(m_wo, wiLocal) : m_material.pdf(m_uv, m_wo, wiLocal);
    }
    /// A direction drawn from the BSDF (Material::sample's conventions).
    std::optional<BsdfSample> sample(float uLobe, Vec2 u) const {
        return m_built ? m_mix.sample(m_wo, uLobe, u) : m_material.sample(m_uv, m_wo, uLobe, u);
    }
    /// sample() in two halves (LobeMix::sampleDirection): where `*needsValue` comes back
    /// true, LobeMix::finishSample with eval and pdf at the direction makes it whole.
    std::optional<BsdfSample> sampleDirection(float uLobe, Vec2 u, bool* needsValue) const {
        if (m_built) return m_mix.sampleDirection(m_wo, uLobe, u, needsValue);
        *needsValue = false;
        return m_material.sample(m_uv, m_wo, uLobe, u);
    }

    /// How the lobe that uLobe picks draws its direction in lanes (LaneDirection), with its
    /// alphas; kNone: by sampleDirection, one vertex at a time.
    LaneDirection laneDirection(float uLobe, float* alphaX, float* alphaY) const {
        if (m_signature == 0 || !(m_wo.z > 0)) return LaneDirection::kNone;
        float uc = 0.0f;
        return m_mix.lobe(m_mix.chooseLobe(uLobe, &uc)).laneDirection(uc, alphaX, alphaY);
    }
    Vec3 woLocal() const { return m_wo; }  ///< the direction to the viewer, local frame

    /// LobeMix::laneSignature of the vertex's mix; 0 where the material evaluates itself.
    uint32_t laneSignature() const { return m_signature; }
    /// The mix and the directions (wo, wiLocal) into lane `lane` of `lanes`.
    void packLane(MixLanes& lanes, int lane, Vec3 wiLocal) const;

private:
    const Material& m_material;
    TexCoord m_uv;
    ShadingSide m_side;
    Vec3 m_wo;
    LobeMix m_mix;
    bool m_built;
    uint32_t m_signature;  // asked twice per vertex (its light sample, its BSDF sample)
};

/// eval and pdf of many vertices, each at a direction of its own: asked for with `add`,
/// answered by `run`, which evaluates the vertices whose mixes share a signature
/// (LobeMix::laneSignature) together in lanes, kMixLanes at a time. A vertex without a
/// signature is evaluated at once, one at a time. Kept from round to round: no allocation
/// once its lists have grown.
class ShadingValues {
public:
    /// Asks for shading.eval(wiLocal) into *f and shading.pdf(wiLocal) into *pdf (null: not
    /// wanted, which spares a vertex evaluated one at a time the density), written by run()
    /// at the latest. `shading`, f and pdf must stay where they are until then.
    void add(const VertexShading& shading, Vec3 wiLocal, Color* f, float* pdf);
    /// Answers everything asked for since the last run.
    void run();
    /// Forgets what was asked for and not answered (a round that an exception cut short
    /// left pointers into arrays that may since have moved).
    void clear() { m_used = 0; }

private:
    struct Request {
        const VertexShading* shading;
        Vec3 wi;
        Color* f;
        float* pdf;
    };
    struct Group {
        uint32_t signature = 0;
        std::vector<Request> requests;
    };
    void runGroup(const Group& group);

    std::vector<Group> m_groups;
    size_t m_used = 0;  // m_groups[0, m_used) hold this run's requests
    MixLanes m_lanes{};
};

/// BSDF sample directions of many vertices, drawn in lanes by kind (LaneDirection): asked
/// for with `add`, drawn by `run`. Kept from round to round like ShadingValues.
class SampledDirections {
public:
    /// Asks for the direction `kind` draws from (wo, u) with GGX alphas (kVisible) into
    /// *wi, and into *drawn whether there is one (the scalar lobe's sample, kept by an
    /// opaque mix). wi and drawn must stay where they are until run().
    void add(LaneDirection kind, Vec3 wo, Vec2 u, float alphaX, float alphaY, Vec3* wi,
             bool* drawn);
    /// Draws everything asked for since the last run.
    void run();
    /// Forgets what was asked for and not drawn (as ShadingValues::clear).
    void clear() {
        m_cosine.clear();
        m_visible.clear();
    }

private:
    struct Request {
        Vec3 wo;
        Vec2 u;
        float alphaX, alphaY;
        Vec3* wi;
        bool* drawn;
    };
    void runKind(LaneDirection kind, const std::vector<Request>& requests);

    std::vector<Request> m_cosine, m_visible;
    DirectionLanes m_lanes{};
};

}  // namespace viscache
