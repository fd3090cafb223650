// Fresnel reflectance and refraction for smooth dielectric interfaces, and the
// reflectance of a conductor.
#pragma once
#include <algorithm>
#include <cmath>
#include <optional>
#include "core/vector.h"

namespace spbpm {

/// Unpolarized Fresnel reflectance for light arriving at cosThetaI (> 0 on the side
/// the normal points to) at an interface with relative IOR eta = n_inside / n_outside.
inline float fresnelDielectric(float cosThetaI, float eta) {
    cosThetaI = std::clamp(cosThetaI, -1.0f, 1.0f);
    if (cosThetaI < 0) {
        eta = 1 / eta;
        cosThetaI = -cosThetaI;
    }
    // cos^2 theta_t = 1 - sin^2 theta_i / eta^2, written so that eta = 1 gives
    // cos theta_t = cos theta_i exactly, even at grazing angles
    float cos2ThetaT = (eta * eta - 1 + cosThetaI * cosThetaI) / (eta * eta);
    if (cos2ThetaT <= 0) return 1;  // total internal reflection
    float cosThetaT = std::sqrt(cos2ThetaT);
    float rParallel = (eta * cosThetaI - cosThetaT) / (eta * cosThetaI + cosThetaT);
    float rPerpendicular = (cosThetaI - eta * cosThetaT) / (cosThetaI + eta * cosThetaT);
    return (rParallel * rParallel + rPerpendicular * rPerpendicular) / 2;
}

/// The diffuse Fresnel reflectance F_dr: the mean of F over a cosine-weighted
/// hemisphere of arriving light, 2 int F(mu, eta) mu dmu, by Mitsuba's fits:
/// Egan and Hilgeman (1973) for eta < 1, d'Eon and Irving (2011) otherwise
/// (relative errors below 0.6 % and 0.2 % for the indices of real materials).
inline float fresnelDiffuseReflectance(float eta) {
    if (eta < 1) return 0.0636f / eta + eta * (eta * -1.4399f + 0.7099f) + 0.6681f;
    const float x = 1 / eta;
    return 0.919317f + x * (-3.4793f + x * (6.75335f + x * (-7.80989f + x * (4.98554f + x * -1.36881f))));
}

/// Unpolarized Fresnel reflectance of a conductor of complex index eta + i k
/// (relative to the outside) for light arriving at |cosThetaI|, as Mitsuba's
/// fresnel_conductor (after Moeller, Optics): eta 0, k 1 reflects everything.
inline float fresnelConductor(float cosThetaI, float eta, float k) {
    const float c = std::min(std::abs(cosThetaI), 1.0f), c2 = c * c, s2 = 1 - c2, s4 = s2 * s2;
    const float t1 = eta * eta - k * k - s2;
    const float a2b2 = std::sqrt(std::max(t1 * t1 + 4 * eta * eta * k * k, 0.0f));
    const float a = std::sqrt(std::max(0.5f * (a2b2 + t1), 0.0f));
    const float t2 = 2 * c * a;
    const float rs = (a2b2 + c2 - t2) / (a2b2 + c2 + t2);
    const float t3 = a2b2 * c2 + s4, t4 = t2 * s2;
    const float rp = rs * (t3 - t4) / (t3 + t4);
    return 0.5f * (rs + rp);
}

struct Refraction {
    Vec3 wt;
    float etaRelative;  // n_transmitted / n_incident
};

/// Snell's law: the direction transmitted from wi (pointing away from the surface)
/// through the interface with normal n and eta = n_inside / n_outside;
/// empty under total internal reflection.
inline std::optional<Refraction> refract(Vec3 wi, Vec3 n, float eta) {
    float cosThetaI = dot(n, wi);
    if (cosThetaI < 0) {
        eta = 1 / eta;
        cosThetaI = -cosThetaI;
        n = -n;
    }
    float cos2ThetaT = (eta * eta - 1 + cosThetaI * cosThetaI) / (eta * eta);  // as in fresnelDielectric
    if (cos2ThetaT <= 0) return std::nullopt;
    float cosThetaT = std::sqrt(cos2ThetaT);
    return Refraction{normalize(-wi / eta + (cosThetaI / eta - cosThetaT) * n), eta};
}

}  // namespace spbpm
