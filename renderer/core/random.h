// PCG32 (O'Neill 2014): small state, good statistics, independent streams;
// a camera path's generator first hands out the stratified pairs of its pixel
// (stratified_sequence.h), then PCG's numbers.
#pragma once
#include <cstdint>
#include "core/hash.h"
#include "core/stratified_sequence.h"
#include "core/vector.h"

namespace spbpm {

class Rng {
public:
    explicit Rng(uint64_t seed = 0, uint64_t stream = 0) { seedWith(seed, stream); }

    void seedWith(uint64_t seed, uint64_t stream) {
        state_ = 0;
        inc_ = (stream << 1u) | 1u;
        nextUint();
        state_ += mix(seed);
        nextUint();
    }

    uint32_t nextUint() {
        uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + inc_;
        auto xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
        auto rot = uint32_t(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31));
    }

    /// Uniform in [0, 1), never 1.
    float uniform() {
        if (stratified_.active()) [[unlikely]]
            return stratified_.next1D();
        return float(nextUint() >> 8) * 0x1p-24f;
    }
    /// Two numbers for one 2D decision (a film position, a point on a light, a
    /// direction): one stratified pair while there are any.
    Vec2 uniform2D() {
        if (stratified_.active()) [[unlikely]]
            return stratified_.next2D();
        const float x = uniform();
        return {x, uniform()};
    }
    /// The next decisions draw from `s` until its pairs are used up.
    void stratify(const StratifiedSequence& s) { stratified_ = s; }

private:
    static uint64_t mix(uint64_t v) { return splitmix64Finalizer(v); }  // decorrelates nearby seeds
    uint64_t state_ = 0, inc_ = 1;
    StratifiedSequence stratified_;
};

}  // namespace spbpm
