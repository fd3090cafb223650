// Blackbody light: Planck's law, and the colour a spectral renderer gives it.
#pragma once
#include "core/vector.h"

namespace spbpm {

/// Planck's spectral radiance at a wavelength in nanometres, in W m^-2 sr^-1 nm^-1
/// (Mitsuba's blackbody spectrum, with its constants, CODATA 2014):
///   B(lambda, T) = 2 h c^2 / (lambda^5 (exp(h c / (lambda k T)) - 1)).
double planckRadiance(double wavelength, double kelvin);

/// The linear sRGB of blackbody light at `kelvin`, as a spectral render shows it
/// (Mitsuba's spectral variants):
/// XYZ = kCieYNormalization * integral of B (x, y, z) over [360, 830] nm, with the
/// colour matching functions of colour_matching.h, to linear sRGB; a negative
/// channel (a deep red light outside the sRGB gamut) is clipped to 0.
/// Requires kelvin > 0.
Vec3 blackbodyRgb(double kelvin);

}  // namespace spbpm
