#include "viscache/scene/sampler.h"

#include <map>

namespace viscache {

namespace {
const std::map<std::string, SamplerType>& byName() {
    static const std::map<std::string, SamplerType> names = {
        {"random", SamplerType::kRandom},        {"stratified", SamplerType::kStratified},
        {"halton", SamplerType::kHalton},        {"sobol", SamplerType::kSobol},
        {"zsobol", SamplerType::kSobol},         {"paddedsobol", SamplerType::kSobol},
        {"lowdiscrepancy", SamplerType::kSobol}, {"02sequence", SamplerType::kSobol},
        {"maxmindist", SamplerType::kSobol},
    };
    return names;
}
}  // namespace

std::optional<SamplerType> parseSamplerType(const std::string& name) {
    const auto it = byName().find(name);
    if (it == byName().end()) return std::nullopt;
    return it->second;
}

const std::vector<std::string>& samplerNames() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> out;
        for (const auto& [name, type] : byName()) out.push_back(name);
        return out;
    }();
    return names;
}

Rng pixelStream(const SamplerDesc& sampler, uint64_t seed, uint64_t pixel, uint32_t pass) {
    const uint64_t streamSeed = hashSeed(seed, pixel, pass);
    if (sampler.type == SamplerType::kRandom) return Rng(streamSeed);
    SequenceState s;
    s.kind = sampler.type == SamplerType::kStratified ? SequenceKind::kStratified
             : sampler.type == SamplerType::kHalton   ? SequenceKind::kHalton
                                                      : SequenceKind::kSobol;
    s.jitter = sampler.jitter;
    s.xStrata = uint16_t(sampler.xSamples);
    s.yStrata = uint16_t(sampler.ySamples);
    s.index = pass;
    s.seed = hashSeed(seed, pixel, 0x5a3b1e);  // per pixel, the same for all its passes
    return Rng(s, streamSeed);
}

}  // namespace viscache
