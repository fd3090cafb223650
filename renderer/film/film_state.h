// A film's sums as bytes, for checkpoints (output/checkpoint.h): readFilmState
// on a film of the same size and bias weight restores exactly what
// writeFilmState saved. The bytes are, in the machine's order,
//     int64 width, height, iterations; the 8 buckets' weights (n, sum w,
//     sum w^2: doubles); per pixel and component the RGB double sums; per
//     pixel and bucket sum Y and sum w Y.
#pragma once
#include <iosfwd>
#include "film/film_accumulator.h"

namespace spbpm {

void writeFilmState(std::ostream& out, const FilmAccumulator& film);
/// Throws std::runtime_error for a short stream or a film of another size
/// (the film is then unchanged).
void readFilmState(std::istream& in, FilmAccumulator& film);

}  // namespace spbpm
