#include "core/stratified_sequence.h"

namespace spbpm {

float StratifiedSequence::next1D() {
    const uint64_t s = nextPairSeed();
    return toUnit(firstCoordinate(shuffledIndex(s), s));
}

Vec2 StratifiedSequence::next2D() {
    const uint64_t s = nextPairSeed();
    const uint32_t i = shuffledIndex(s);
    return {toUnit(firstCoordinate(i, s)), toUnit(nestedUniformScramble(sobolSecond(i), uint32_t((s * 0xD1342543DE82EF95ULL) >> 32)))};
}

}  // namespace spbpm
