#pragma once
// PCG32 random number generator (O'Neill 2014). Randomness is always explicit: every
// consumer receives an Rng seeded from (user seed, pixel, pass), so renders are reproducible
// whatever the thread schedule. A pixel's camera samples may instead draw their floats from
// a low-discrepancy sequence (util/sample_sequence.h): dimension after dimension of the pass's
// sample, in the order the integrator asks for them.

#include <cstdint>

#include "viscache/util/hash.h"
#include "viscache/util/math.h"
#include "viscache/util/sample_sequence.h"

namespace viscache {

/// PCG32 (XSH RR variant): small state, good statistics, fast.
class Rng {
public:
    /// Seeds the generator; `stream` selects one of 2^63 independent sequences.
    explicit Rng(uint64_t seed = 0x853c49e6748fea9bull, uint64_t stream = 0xda3e39cb94b95bdbull) {
        m_state = 0;
        m_inc = (stream << 1u) | 1u;
        nextUint();
        m_state += seed;
        nextUint();
    }

    uint32_t nextUint() {
        uint64_t old = m_state;
        m_state = old * 6364136223846793005ull + m_inc;
        uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
        uint32_t rot = static_cast<uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31));
    }

    /// A stream whose floats come from `sequence` (its dimensions counted from
    /// sequence.dim); nextUint stays PCG32's, seeded by `seed`.
    Rng(const SequenceState& sequence, uint64_t seed) : Rng(seed) { m_sequence = sequence; }

    /// Uniform float in [0, 1): the sequence's next dimension, or PCG32's (past the
    /// sequence's first kSequenceDimensions dimensions too).
    float nextFloat() {
        if (m_sequence.kind != SequenceKind::kIndependent && m_sequence.dim < kSequenceDimensions)
            return fromSequence1D(m_sequence);
        return independentFloat();
    }
    /// Two floats: the sequence's next pair of dimensions (one 2D point), or PCG32's.
    Vec2 next2D() {
        if (m_sequence.kind != SequenceKind::kIndependent && m_sequence.dim < kSequenceDimensions)
            return fromSequence2D(m_sequence);
        float a = nextFloat();
        return {a, nextFloat()};
    }
    /// A float that takes no dimension of the sequence: for choices that gain nothing from
    /// stratification (which cached record answers). PCG32's next float, as nextFloat() is
    /// for independent streams.
    float independentFloat() { return unitFloat(nextUint()); }

    /// Continuation `c` (>= 1) of a split path: a stream of its own that goes on from the
    /// same dimension, its sequence values from another randomisation of the sequence (the
    /// seed that scrambles it, mixed with c), so that each continuation keeps the
    /// stratification across a pixel's samples and the continuations are independent;
    /// PCG32 reseeded alike.
    Rng continuation(uint32_t c) const {
        Rng r(hashSeed(m_state, m_inc, c));
        r.m_sequence = m_sequence;
        r.m_sequence.seed = hashSeed(m_sequence.seed, c, 0x5b117);
        return r;
    }

    /// Dimensions a sequence stream draws from its sequence (sample_sequence.h).
    static constexpr uint32_t kSequenceDimensions = viscache::kSequenceDimensions;

private:
    /// The sequence's value(s) at its current dimension, which then moves past them.
    static float fromSequence1D(SequenceState& s) {
        const float v = sequence1D(s);
        s.dim += 1;
        return v;
    }
    static Vec2 fromSequence2D(SequenceState& s) {
        const Vec2 v = sequence2D(s);
        s.dim += 2;
        return v;
    }

    uint64_t m_state;
    uint64_t m_inc;
    SequenceState m_sequence;
};

}  // namespace viscache
