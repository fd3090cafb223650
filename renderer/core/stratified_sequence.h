// The first numbers of a camera path, stratified across a pixel's iterations:
// padded, shuffled, Owen-scrambled Sobol points (Burley 2020, "Practical
// Hash-based Owen Scrambling"; pbrt-v4's PaddedSobolSampler).
//
// Each 2D decision of a path (its film position, the point drawn on a light,
// the direction drawn at a vertex...) takes its own pair of dimensions. Pair k
// of a pixel's n-th point is the 2D Sobol point (a (0,2)-sequence) of index
// shuffle_k(n), each coordinate then Owen-scrambled, with seeds hashed from
// (render seed, pixel, sequence, k):
//   - the shuffle is a nested uniform scramble of the index's bits from the
//     most significant down, which maps every aligned block of 2^m indices onto
//     another; an aligned block of a (0,2)-sequence is a (0,m,2)-net, and
//     Owen scrambling keeps nets. So any 2^m consecutive points of a pair,
//     from a multiple of 2^m, put one point in each of its elementary
//     intervals (every 2^a x 2^b grid with a + b = m), at any m: the render is
//     progressive;
//   - each point alone is uniform in [0,1)^2 (Owen scrambling), and distinct
//     pairs are independent (their own shuffles and scrambles), so every
//     estimate stays unbiased;
//   - a 1D decision takes the first coordinate of a pair.
// Iteration i of a render is point i / kSequences of sequence i mod
// kSequences: the film's buckets (film_accumulator.h) are then independent
// randomizations, and the spread between them is the error of their mean.
#pragma once
#include <cstdint>
#include "core/hash.h"
#include "core/vector.h"

namespace spbpm {

class StratifiedSequence {
public:
    static constexpr int kSequences = 8;  // FilmSums::kBuckets (a static_assert there checks it)
    static constexpr int kPairs = 6;      // the pairs a path draws before it turns to independent numbers

    StratifiedSequence() = default;
    /// The pairs of `pixel` (any stream id) at global iteration `iteration`.
    StratifiedSequence(uint64_t seed, int64_t iteration, uint64_t pixel)
        : seed_(mix(mix(seed ^ 0x5851F42D4C957F2DULL) + pixel * kSequences + uint64_t(iteration) % kSequences)),
          index_(uint32_t(uint64_t(iteration) / kSequences)),
          left_(kPairs) {}

    /// Pairs are left to draw from.
    bool active() const { return left_ > 0; }
    /// The next pair's first coordinate (its second is not drawn). Out of line,
    /// as next2D: Rng::uniform's hot loops keep only the test of active().
    float next1D();
    Vec2 next2D();

    static uint32_t reverseBits(uint32_t x) {
        x = __builtin_bswap32(x);
        x = ((x & 0x0f0f0f0fu) << 4) | ((x >> 4) & 0x0f0f0f0fu);
        x = ((x & 0x33333333u) << 2) | ((x >> 2) & 0x33333333u);
        return ((x & 0x55555555u) << 1) | ((x >> 1) & 0x55555555u);
    }
    /// A hash in which every bit depends only on the bits below it (Vegdahl
    /// 2021, "Building a better LK hash"): on reversed bits, an Owen scramble.
    static uint32_t lkHash(uint32_t x, uint32_t seed) {
        x ^= x * 0x3d20adeau;
        x += seed;
        x *= (seed >> 16) | 1u;
        x ^= x * 0x05526c56u;
        x ^= x * 0x53a22864u;
        return x;
    }
    /// Owen scrambling of a fraction's bits (most significant first): each bit
    /// flipped by a hash of those above it.
    static uint32_t nestedUniformScramble(uint32_t x, uint32_t seed) { return reverseBits(lkHash(reverseBits(x), seed)); }
    /// The second dimension of the Sobol sequence (Pascal's matrix mod 2).
    static uint32_t sobolSecond(uint32_t index) {
        uint32_t x = 0;
        for (uint32_t v = 0x80000000u; index; index >>= 1, v ^= v >> 1)
            if (index & 1) x ^= v;
        return x;
    }

private:
    static uint64_t mix(uint64_t v) { return splitmix64Finalizer(v); }
    static float toUnit(uint32_t bits) { return float(bits >> 8) * 0x1p-24f; }
    /// The seed of the next pair, which is used up.
    uint64_t nextPairSeed() { return mix(seed_ + uint64_t(kPairs - left_--) * 0x9E3779B97F4A7C15ULL); }
    /// The index shuffled for the pair of seed s.
    uint32_t shuffledIndex(uint64_t s) const { return nestedUniformScramble(index_, uint32_t(s >> 32)); }
    /// The first dimension, the index's bits reversed, Owen-scrambled:
    /// reverse(lk(reverse(reverse(i)))) = reverse(lk(i)).
    static uint32_t firstCoordinate(uint32_t index, uint64_t seed) { return reverseBits(lkHash(index, uint32_t(seed))); }

    uint64_t seed_ = 0;
    uint32_t index_ = 0;
    int32_t left_ = 0;  // the pairs left; 0: inactive
};

}  // namespace spbpm
