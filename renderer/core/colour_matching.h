// The CIE 1931 2-degree colour matching functions and the D65 illuminant, as
// Mitsuba 3.9.1 tabulates them (every 5 nm from 360 to 830 nm, linear between),
// and XYZ to linear sRGB (Rec. 709 primaries, D65 white). What turns a spectrum
// into spbpm's colours: Mitsuba's spectra (scene/mitsuba/spectrum.h) and
// blackbody light (blackbody.h).
#pragma once
#include "core/vector.h"

namespace spbpm {

constexpr double kCieMinWavelength = 360, kCieMaxWavelength = 830;  // nanometres
/// 1 / the integral of y over [360, 830] nm (Mitsuba's MI_CIE_Y_NORMALIZATION):
/// a spectrum of 1 at every wavelength has Y = 1.
constexpr double kCieYNormalization = 1.0 / 106.7502593994140625;

struct CieSample {
    double x, y, z;  // the colour matching functions
    double d65;      // D65, divided by 98.99741751876255 (Mitsuba's MI_CIE_D65_NORMALIZATION)
};

/// The tables at a wavelength in nanometres, linear between their samples, and
/// those of the nearest end outside [360, 830].
CieSample cieAt(double wavelength);

/// Linear sRGB of a colour in XYZ.
Vec3 xyzToLinearSrgb(const double xyz[3]);

}  // namespace spbpm
