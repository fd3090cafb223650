#include "lights/medium_light.h"
#include <cmath>
#include "core/random.h"
#include "core/warp.h"

namespace spbpm {

namespace {

/// sigma(x): the largest channel of the extinction.
float collisionScale(const MediumCoefficients& c) { return c.sigmaT.maxValue(); }

constexpr int kPowerSamples = 4096;

/// The techniques' densities at a point drawn with density p (per unit volume).
EmissionDensity densities(float p, const MediumCoefficients& c) { return {p, uniformSpherePdf(), p, collisionScale(c), false}; }

}  // namespace

MediumLight::MediumLight(const Medium& medium) : medium_(medium) {
    // The flux 4 pi (integral of sigma_a Le dV), estimated from a fixed sequence
    // of drawn points: it only decides how often the light is chosen.
    Rng rng(0x5eed, 0);
    double sum[3] = {0, 0, 0};
    const EmitterSampler& emitters = medium.emitters();
    if (emitters.empty()) return;
    reference_ = emitters.sample(Vec3(0.5f), 0.5f).p;
    for (int i = 0; i < kPowerSamples; ++i) {
        const EmitterPoint x = emitters.sample({rng.uniform(), rng.uniform(), rng.uniform()}, rng.uniform());
        if (!(x.pdf > 0)) continue;
        const Rgb e = medium.at(x.p).emission;
        sum[0] += double(e.r) / x.pdf, sum[1] += double(e.g) / x.pdf, sum[2] += double(e.b) / x.pdf;
    }
    const double flux = 4 * double(kPi) / kPowerSamples;
    power_ = Rgb(float(sum[0] * flux), float(sum[1] * flux), float(sum[2] * flux));
}

EmissionDensity MediumLight::densityAt(Vec3 x, const MediumCoefficients& c) const {
    return densities(medium_.emitters().pdf(x), c);
}

std::optional<LightSample> MediumLight::sampleLi(Vec3 ref, Vec2 u, Vec2 uPrimitive) const {
    const EmitterPoint x = medium_.emitters().sample({u.x, u.y, uPrimitive.y}, uPrimitive.x);
    const MediumCoefficients c = medium_.at(x.p);
    const float sigma = collisionScale(c), d2 = lengthSquared(x.p - ref);
    if (c.emission.isBlack() || !(x.pdf > 0) || !(sigma > 0) || !(d2 > 0)) return std::nullopt;
    LightSample ls;
    ls.wi = (x.p - ref) / std::sqrt(d2);
    ls.target = x.p;
    ls.Li = c.emission / sigma;
    ls.pdf = x.pdf * d2 / sigma;
    ls.distance2 = d2;
    ls.density = densities(x.pdf, c);
    return ls;
}

std::optional<EmissionSample> MediumLight::sampleEmission(Vec2 uPosition, Vec2 uDirection, Vec2 uPrimitive) const {
    const EmitterPoint x = medium_.emitters().sample({uPosition.x, uPosition.y, uPrimitive.y}, uPrimitive.x);
    const MediumCoefficients c = medium_.at(x.p);
    if (c.emission.isBlack() || !(x.pdf > 0)) return std::nullopt;
    EmissionSample e;
    e.o = x.p;
    e.d = sampleUniformSphere(uDirection);
    e.flux = c.emission / (x.pdf * uniformSpherePdf());
    e.medium = &medium_;
    e.density = densities(x.pdf, c);
    return e;
}

}  // namespace spbpm
