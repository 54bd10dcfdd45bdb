#pragma once
// A weighted mixture of up to kMaxLobes lobes: the BSDF of one shading point. It makes eval,
// pdf and sample consistent: eval sums every non-delta lobe, pdf is the selection-weighted
// mixture of their densities, and a non-delta sample returns exactly that eval and pdf.

#include <cmath>
#include <cstddef>
#include <new>
#include <optional>
#include <type_traits>
#include <utility>

#include "viscache/scene/bxdf.h"

namespace viscache {

/// A stack-allocated set of lobes with selection weights.
class LobeMix {
public:
    static constexpr int kMaxLobes = 5;
    static_assert(kMaxLobes == kMixLanesLobes);

    /// `opaque`: wo and wi must both be above the surface (wo.z, wi.z > 0), else zero.
    explicit LobeMix(bool opaque) : m_opaque(opaque) {}
    LobeMix(const LobeMix&) = delete;
    LobeMix& operator=(const LobeMix&) = delete;

    /// Adds a lobe of type T built from `args`, chosen by `sample` with probability
    /// proportional to `weight` (an estimate of its albedo; lobes of weight <= 0 are dropped).
    template <typename T, typename... Args>
    void add(float weight, Args&&... args) {
        static_assert(std::is_base_of_v<Bxdf, T> && std::is_trivially_destructible_v<T>);
        static_assert(sizeof(T) <= kSlotBytes && alignof(T) <= alignof(std::max_align_t));
        if (!(weight > 0) || m_count == kMaxLobes) return;
        m_lobes[m_count] = new (m_storage + m_count * kSlotBytes) T(std::forward<Args>(args)...);
        m_weights[m_count] = weight;
        m_totalWeight += weight;
        ++m_count;
    }

    int lobeCount() const { return m_count; }
    /// Sum of the non-delta lobes' values.
    Color eval(Vec3 wo, Vec3 wi) const;
    /// eval(wo, wi[k]) into out[k] (overwritten) for a batch of directions, in lanes.
    void evalBatch(Vec3 wo, const DirectionBatch& wi, ColorBatch out) const;
    /// Mixture density of the non-delta lobes (selection probability times lobe pdf).
    float pdf(Vec3 wo, Vec3 wi) const;
    /// Picks a lobe with `uLobe` (re-used, rescaled, for the lobe's own discrete choice) and
    /// samples it; delta samples get their pdf multiplied by the selection probability.
    std::optional<BsdfSample> sample(Vec3 wo, float uLobe, Vec2 u) const;
    /// The first half of `sample`: the lobe picked and its direction drawn. Where
    /// `*needsValue` comes back true, the sample is finished by finishSample with eval and
    /// pdf at its direction (a caller may evaluate many such in lanes); otherwise it is whole.
    std::optional<BsdfSample> sampleDirection(Vec3 wo, float uLobe, Vec2 u, bool* needsValue) const;
    /// The second half: `s` with the mix's value f and density pdf at s.wi, or none.
    static std::optional<BsdfSample> finishSample(BsdfSample s, Color f, float pdf) {
        s.f = f;
        s.pdf = pdf;
        if (!(s.pdf > 0) || !std::isfinite(s.pdf) || !s.f.isFinite() || s.f.isBlack())
            return std::nullopt;
        return s;
    }

    /// The lobe that `sample` picks for uLobe, and into *uc the number its own discrete
    /// choice gets.
    int chooseLobe(float uLobe, float* uc) const;
    const Bxdf& lobe(int i) const { return *m_lobes[i]; }  ///< 0 <= i < lobeCount()

    /// This mix's lobe kinds for evaluation in lanes (mix_lanes.h); 0 where the mix is not
    /// opaque or one of its lobes has no kernel there.
    uint32_t laneSignature() const;
    /// Writes the weights and lobe parameters into lane `lane` of `lanes`, whose signature
    /// is this mix's.
    void packLane(MixLanes& lanes, int lane) const;

private:
    static constexpr size_t kSlotBytes = 96;
    bool rejects(Vec3 wo, Vec3 wi) const { return m_opaque && (wo.z <= 0 || wi.z <= 0); }

    alignas(std::max_align_t) std::byte m_storage[kMaxLobes * kSlotBytes];
    const Bxdf* m_lobes[kMaxLobes] = {};
    float m_weights[kMaxLobes] = {};
    float m_totalWeight = 0;
    int m_count = 0;
    bool m_opaque;
};

}  // namespace viscache
