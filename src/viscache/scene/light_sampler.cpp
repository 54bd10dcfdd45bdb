#include "viscache/scene/light_sampler.h"

namespace viscache {

namespace {
std::vector<float> powers(const std::vector<std::unique_ptr<Light>>& lights) {
    std::vector<float> p;
    p.reserve(lights.size());
    for (const auto& l : lights) {
        float w = l ? l->power() : 0.0f;
        p.push_back(std::isfinite(w) && w > 0 ? w : 0.0f);
    }
    // One light: take it always, even if its power is 0 (a light that is there must be
    // sampled; zero power also makes the distribution uniform anyway).
    if (p.size() == 1) p[0] = 1.0f;
    return p;
}
}  // namespace

LightSampler::LightSampler(const std::vector<std::unique_ptr<Light>>& lights)
    : m_distribution(powers(lights)) {
    m_lights.reserve(lights.size());
    for (size_t i = 0; i < lights.size(); ++i) {
        m_lights.push_back(lights[i].get());
        if (lights[i]) m_index.emplace(lights[i].get(), i);
    }
}

size_t LightSampler::sampleIndex(float u, float* pmf, float* uRemapped) const {
    if (m_lights.empty()) {
        if (pmf) *pmf = 0.0f;
        if (uRemapped) *uRemapped = u;
        return 0;
    }
    return m_distribution.sampleDiscrete(u, pmf, uRemapped);
}

const Light* LightSampler::sample(float u, float* pmf) const {
    if (m_lights.empty()) {
        if (pmf) *pmf = 0.0f;
        return nullptr;
    }
    return m_lights[m_distribution.sampleDiscrete(u, pmf)];
}

float LightSampler::pmf(const Light* light) const {
    auto it = m_index.find(light);
    return it == m_index.end() ? 0.0f : pmf(it->second);
}

float LightSampler::pmf(size_t index) const {
    return index < m_lights.size() ? m_distribution.discretePmf(index) : 0.0f;
}

}  // namespace viscache
