#include "scene/mitsuba/spectrum.h"
#include <algorithm>
#include "core/colour_matching.h"

namespace spbpm::mitsuba {
namespace {

constexpr int kSteps = 1000;  // Mitsuba's spectrum_list_to_srgb

}  // namespace

Vec3 spectrumToSrgb(const SampledSpectrum& s, SpectrumRole role) {
    double xyz[3] = {0, 0, 0};
    const bool d65 = role != SpectrumRole::Emission;
    for (int i = 0; i < kSteps; ++i) {
        const double w = kCieMinWavelength + i / double(kSteps - 1) * (kCieMaxWavelength - kCieMinWavelength);
        if (w < s.wavelengths.front() || w > s.wavelengths.back()) continue;
        const auto hi = size_t(std::upper_bound(s.wavelengths.begin(), s.wavelengths.end(), w) - s.wavelengths.begin());
        const size_t b = std::min(hi, s.wavelengths.size() - 1), a = b - 1;
        const double t = (w - s.wavelengths[a]) / (s.wavelengths[b] - s.wavelengths[a]);
        const double v = s.values[a] * (1 - t) + s.values[b] * t;
        const CieSample cie = cieAt(w);
        const double weight = v * (d65 ? cie.d65 : 1);
        xyz[0] += cie.x * weight;
        xyz[1] += cie.y * weight;
        xyz[2] += cie.z * weight;
    }
    for (double& c : xyz) c *= (kCieMaxWavelength - kCieMinWavelength) / kSteps * kCieYNormalization;
    const Vec3 rgb = xyzToLinearSrgb(xyz);
    auto clip = [role](float c) { return role == SpectrumRole::Reflectance ? std::clamp(c, 0.0f, 1.0f) : std::max(c, 0.0f); };
    return {clip(rgb.x), clip(rgb.y), clip(rgb.z)};
}

}  // namespace spbpm::mitsuba
