#include "lights/area_light.h"
#include <cmath>
#include "core/frame.h"
#include "core/warp.h"

namespace spbpm {

float AreaLight::pdfLi(Vec3 ref, const SurfaceHit& onLight) const {
    Vec3 d = onLight.p - ref;
    float cosLight = std::abs(dot(onLight.ng, normalize(d)));
    if (cosLight == 0) return 0;
    // area density 1/A converted to solid angle: d^2 / (|cos theta_l| A)
    return float(lengthSquared(d) / (cosLight * shape_.area()));
}

std::optional<LightSample> AreaLight::sampleLi(Vec3 ref, Vec2 u, Vec2 uPrimitive) const {
    SurfacePoint s = shape_.sampleArea(u, uPrimitive.x);
    Vec3 d = s.p - ref;
    float dist2 = lengthSquared(d);
    if (dist2 == 0) return std::nullopt;
    Vec3 wi = d / std::sqrt(dist2);
    if (!emits(s.n, -wi)) return std::nullopt;
    float cosLight = std::abs(dot(s.n, wi));
    LightSample ls;
    ls.wi = wi;
    ls.target = s.p + faceForward(s.n, -wi) * shape_.offsetScale();
    ls.Li = radiance_.at(s.uv);
    ls.pdf = float(dist2 / (cosLight * shape_.area()));
    ls.distance2 = dist2;
    ls.density = emissionDensity(s.n, -wi);
    return ls;
}

std::optional<EmissionSample> AreaLight::sampleEmission(Vec2 uPosition, Vec2 uDirection, Vec2 uPrimitive) const {
    SurfacePoint s = shape_.sampleArea(uPosition, uPrimitive.x);
    Vec3 n = s.n;
    if (shape_.twoSided) {  // pick a side with probability 1/2, reusing the direction sample
        if (uDirection.x < 0.5f) {
            n = -n;
            uDirection.x *= 2;
        } else {
            uDirection.x = 2 * uDirection.x - 1;
        }
    }
    Vec3 local = sampleCosineHemisphere(uDirection);
    if (local.z <= 0) return std::nullopt;
    Vec3 d = Frame(n).toWorld(local);
    // Phi = Le cos / ((1/A) (cos/pi) p(side)) = Le pi A / p(side)
    float sides = shape_.twoSided ? 2.0f : 1.0f;
    EmissionSample e{s.p + n * shape_.offsetScale(), d, radiance_.at(s.uv) * float(kPi * shape_.area() * sides), {}};
    if (shape_.isMediumBoundary) e.medium = dot(n, s.n) > 0 ? shape_.exterior : shape_.interior;
    e.density = emissionDensity(s.n, d);
    return e;
}

/// Uniform in area (sampleLi too), cosine-distributed about the side's normal,
/// each side of a two-sided light with probability 1/2.
EmissionDensity AreaLight::emissionDensity(Vec3 n, Vec3 w) const {
    const float cosine = std::abs(dot(n, w)), sides = shape_.twoSided ? 2.0f : 1.0f;
    const float perArea = float(1 / shape_.area());
    return {perArea, emits(n, w) ? cosine * kInvPi / sides : 0, perArea, cosine, false};
}

/// Of a texture, its mean over the texture coordinates stands for its mean over the
/// area: the power only weighs how often the light is chosen.
Rgb AreaLight::power() const {
    return shape_.emission * float(kPi * shape_.area() * (shape_.twoSided ? 2 : 1));
}

/// A point of the surface stepped well off its front side (or any side for a
/// two-sided light, whose both sides lie in the same medium unless it is a boundary).
Vec3 AreaLight::referencePoint() const {
    SurfacePoint s = shape_.sampleArea({0.5f, 0.5f}, 0.5f);
    return s.p + s.n * (64 * shape_.offsetScale());
}

}  // namespace spbpm
