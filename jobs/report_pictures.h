// The pictures of a job's card in the morning report, each a PNG embedded in
// the page as a data: URI, so that report.html stays one file that opens
// offline: a thumbnail of the render and, for a job with a reference, the
// render, the reference, their difference and a false-colour map of each
// pixel's error in units of the error both images expect,
//     z_p = (Y_p - Yref_p) / sqrt(e_p^2 + eref_p^2),
// Y the luminance and e the EXR's `error.Y` (the reference's taken as 0 where
// it has none: a Mitsuba render, say). Where the render agrees with its
// reference, z is noise of about unit spread; a material 10 % too dark shows
// as a blue shape.
#pragma once
#include <optional>
#include <string>
#include "core/image.h"

namespace spbpm {

/// The pictures are scaled down (by whole-pixel box filtering) to at most this wide.
constexpr int kPictureWidth = 240;
/// The difference picture shows |render - reference| * kDifferenceGain.
constexpr double kDifferenceGain = 8;
/// The error map's colours run from -kErrorMapRange (blue: the render darker)
/// through white (0) to +kErrorMapRange (red: brighter) expected errors.
constexpr double kErrorMapRange = 4;

struct ComparisonPictures {
    std::string render, reference, difference, errorMap;  // data: URIs; errorMap "" without the render's error.Y
    int width = 0, height = 0;                             // of the pictures
    double shareBeyond3 = 0;     // of the pixels with |z| > 3 (Gaussian noise: 0.27 %; the estimated errors' tails are heavier)
    bool referenceHasError = false;  // the reference's own error.Y went into z
};

/// "data:image/png;base64,...".
std::string pngDataUri(const std::string& pngBytes);

/// The render's thumbnail, through the display transform.
std::string thumbnailUri(const FloatImage& linear);

/// Reads both EXRs. Throws std::runtime_error naming the file that cannot be
/// read, or the two sizes when they differ.
ComparisonPictures comparisonPictures(const std::string& renderExr, const std::string& referenceExr);

/// A finished job's pictures: its thumbnail and, with a reference, the
/// comparison; `problem` says why some are missing (a file that cannot be read).
struct JobPictures {
    std::string thumbnail;
    std::optional<ComparisonPictures> comparison;
    std::string problem;
};

/// The pictures of renderExr (against referenceExr, unless ""), made once and
/// kept in cacheFile until either file changes: the report is rewritten after
/// every job, and reading every finished job's images each time would cost
/// as much as the night's queue is long.
JobPictures jobPictures(const std::string& renderExr, const std::string& referenceExr, const std::string& cacheFile);

/// The error map's colour scale as a CSS linear-gradient (left: -kErrorMapRange).
std::string errorMapGradientCss();

}  // namespace spbpm
