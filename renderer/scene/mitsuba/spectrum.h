// Spectra given at wavelengths (Mitsuba's <spectrum value="400:0.1, 500:0.5, ...">
// or filename=".spd"), turned into linear sRGB as Mitsuba 3's RGB variants turn
// them: the spectrum, linear between its samples and zero outside them, times the
// CIE 1931 curves (and, but for light, D65), summed at 1000 wavelengths over
// [360, 830] nm, in XYZ normalized so that a spectrum of 1 under D65 has luminance
// 1, then to sRGB; a reflectance is clipped to [0, 1], anything else to >= 0.
#pragma once
#include <vector>
#include "core/vector.h"

namespace spbpm::mitsuba {

struct SampledSpectrum {
    std::vector<double> wavelengths, values;  // nanometres, strictly increasing; at least two
};

enum class SpectrumRole {
    Reflectance,  // weighted by D65, clipped to [0, 1]
    Unbounded,    // weighted by D65, clipped to >= 0 (eta, k)
    Emission      // not weighted (light), clipped to >= 0
};

Vec3 spectrumToSrgb(const SampledSpectrum& s, SpectrumRole role);

}  // namespace spbpm::mitsuba
