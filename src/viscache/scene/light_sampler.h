#pragma once
// Chooses one light per next-event estimate, proportionally to the lights' power.

#include <cstddef>
#include <memory>
#include <unordered_map>
#include <vector>

#include "viscache/scene/light.h"
#include "viscache/util/distribution.h"

namespace viscache {

/// Discrete distribution over a scene's lights by Light::power() (pbrt's "power" light
/// sampler). Uniform when there is a single light or every power is zero (or not finite).
/// Holds non-owning pointers: the lights must outlive it and be preprocessed before it is
/// built, since distant and infinite lights know their power only then.
class LightSampler {
public:
    /// Builds the distribution over `lights` (may be empty).
    explicit LightSampler(const std::vector<std::unique_ptr<Light>>& lights);

    /// Picks a light for `u` in [0,1); `pmf` (may be null) receives its probability.
    /// nullptr (pmf 0) when there are no lights.
    const Light* sample(float u, float* pmf) const;
    /// Like sample() but returns the index into the vector given to the constructor
    /// (size() when there are no lights); `uRemapped` (may be null) receives u rescaled to
    /// [0,1) within the chosen light's slot, so one random number serves both choices.
    size_t sampleIndex(float u, float* pmf, float* uRemapped = nullptr) const;
    /// Probability that sample() returns `light` (0 for a light not in the set).
    float pmf(const Light* light) const;
    /// Probability of the light at `index` (0 out of range).
    float pmf(size_t index) const;
    /// Number of lights.
    size_t size() const { return m_lights.size(); }

private:
    std::vector<const Light*> m_lights;
    std::unordered_map<const Light*, size_t> m_index;
    Distribution1D m_distribution;
};

}  // namespace viscache
