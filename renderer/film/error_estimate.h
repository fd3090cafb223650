// The film's estimate of its own error, without a reference: the spec's
// relative RMS error of luminance (film/accuracy.h), from the spread of the
// film's bucket sums and the bias fitted to them (film_accumulator.h has the
// model). Per pixel, the variance of the mean (from the spread of the bucket
// means) plus the squared bias (from the fitted beta, its own variance taken
// out); the bias terms are summed over the image first, and the sum counts
// only as far as it exceeds its own standard error.
#pragma once
#include <cstdint>
#include <vector>
#include "film/film_accumulator.h"

namespace spbpm {

/// The estimate exists from this many iterations on (eight in every bucket:
/// fewer leave the fitted bias too noisy to stop a render on).
inline constexpr int64_t kMinIterationsForError = 8 * FilmSums::kBuckets;

/// The estimated relative RMS error of the film's image; infinite before
/// kMinIterationsForError iterations.
double estimatedError(const FilmAccumulator& film);
/// The estimated RMS error of each pixel's luminance (the EXR's error layer):
/// sqrt(var + max(0, bias2 - sigma_J)), the variance of its mean plus its
/// squared bias less that term's own jackknife standard error (the image's
/// rule, per pixel); infinite before it is available.
std::vector<float> errorImage(const FilmAccumulator& film);

}  // namespace spbpm
