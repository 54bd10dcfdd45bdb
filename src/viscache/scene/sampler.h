#pragma once
// The camera-sample generator a pbrt-v3 scene names (`Sampler`), and the random stream it
// gives each pixel's pass (util/sample_sequence.h).

#include <optional>
#include <string>
#include <vector>

#include "viscache/util/rng.h"

namespace viscache {

/// The sample generators: pbrt-v3's names map onto these (parseSamplerType).
enum class SamplerType {
    kRandom,      ///< independent random numbers
    kStratified,  ///< jittered strata per dimension
    kHalton,      ///< digit-scrambled Halton
    kSobol,       ///< scrambled Sobol pairs
};

/// A sampler and its parameters as the scene gives them.
struct SamplerDesc {
    SamplerType type = SamplerType::kSobol;  ///< where a scene names none
    std::string name = "zsobol";             ///< as the scene or --sampler wrote it
    int xSamples = 4, ySamples = 4;          ///< stratified: strata in x and y
    bool jitter = true;                      ///< stratified: jittered in its stratum
};

/// random; stratified; halton; sobol, zsobol, paddedsobol, lowdiscrepancy, 02sequence and
/// maxmindist (all drawn as scrambled Sobol: pbrt-v3's (0, 2)-sequence and max-min-
/// distance samplers are per-pixel (0, 2)-sequences too, scrambled differently). nullopt for
/// anything else.
std::optional<SamplerType> parseSamplerType(const std::string& name);
/// The names parseSamplerType knows, for messages and --sampler's choices.
const std::vector<std::string>& samplerNames();

/// The stream of pixel `pixel`'s sample `pass` under `seed`: for kRandom exactly the PCG32
/// stream Rng(hashSeed(seed, pixel, pass)), otherwise the sequence's sample `pass`, randomised
/// per pixel, from dimension 0 (Rng::kSequenceDimensions of them, then PCG32's).
Rng pixelStream(const SamplerDesc& sampler, uint64_t seed, uint64_t pixel, uint32_t pass);

}  // namespace viscache
