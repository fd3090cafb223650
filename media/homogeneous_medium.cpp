#include "media/homogeneous_medium.h"
#include <cmath>
#include "core/blackbody.h"
#include "core/scene_node.h"

namespace spbpm {

HomogeneousMedium::HomogeneousMedium(std::string name, MediumCoefficients c, PhaseFunction phase)
    : Medium(std::move(name), phase, c.sigmaT.r == c.sigmaT.g && c.sigmaT.g == c.sigmaT.b), c_(c) {
    emits_ = !c.emission.isBlack();
}

namespace {

/// Le from `emission` or `temperature`, times emission_scale.
Rgb emittedRadiance(const SceneNode& node) {
    if (node.has("temperature") && node.has("emission")) node.failAt("temperature", "give either emission or temperature");
    const float scale = float(node.getNumberIn("emission_scale", 1, 0, INFINITY));
    if (node.has("temperature")) {
        const Vec3 b = blackbodyRgb(node.getNumberIn("temperature", 0, 0x1p-126, INFINITY));
        return Rgb(b.x, b.y, b.z) * scale;
    }
    return node.getRgbIn("emission", Rgb(0), 0, INFINITY) * scale;
}

}  // namespace

void HomogeneousMedium::setEmitterBoxes(const std::vector<Bounds3>& boxes) {
    if (emits_) emitters_ = EmitterSampler::ofBoxes(boxes);
}

// Keys of the `homogeneous` medium:
// | key     | default   | range         | meaning                                   |
// |---------|-----------|---------------|-------------------------------------------|
// | sigma_t | 1         | [0, inf)      | extinction, a colour; with albedo         |
// | albedo  | 1         | [0, 1]        | a colour: sigma_s = albedo * sigma_t      |
// | sigma_a | 0         | [0, inf)      | absorption, a colour; instead of sigma_t  |
// | sigma_s | 0         | [0, inf)      | scattering, a colour; instead of albedo   |
// | scale   | 1         | [0, inf)      | multiplies sigma_t and sigma_s            |
// | phase   | isotropic | isotropic, hg | the phase function, a mapping with a type |
// | emission | 0        | [0, inf)      | emitted radiance Le, a colour: the medium emits sigma_a Le |
// | temperature | none  | (0, inf)      | kelvin: Le is blackbody light instead of `emission` |
// | emission_scale | 1  | [0, inf)      | multiplies Le                             |
std::unique_ptr<Medium> HomogeneousMedium::create(const std::string& name, const SceneNode& node) {
    MediumCoefficients c;
    if (node.has("sigma_t") || node.has("albedo")) {
        for (const char* key : {"sigma_a", "sigma_s"})
            if (node.has(key)) node.failAt(key, "give either sigma_t and albedo, or sigma_a and sigma_s");
        c.sigmaT = node.getRgbIn("sigma_t", Rgb(1), 0, INFINITY);
        c.sigmaS = c.sigmaT * node.getRgbIn("albedo", Rgb(1), 0, 1);
    } else {
        if (!node.has("sigma_a") && !node.has("sigma_s"))
            node.fail("give its extinction: sigma_t (with albedo), or sigma_a and sigma_s");
        Rgb sigmaA = node.getRgbIn("sigma_a", Rgb(0), 0, INFINITY);
        c.sigmaS = node.getRgbIn("sigma_s", Rgb(0), 0, INFINITY);
        c.sigmaT = sigmaA + c.sigmaS;
    }
    float scale = float(node.getNumberIn("scale", 1, 0, INFINITY));
    c.sigmaT *= scale;
    c.sigmaS *= scale;
    if (!c.sigmaT.isFinite()) node.fail("the extinction overflows");
    PhaseFunction phase = PhaseFunction::ofMedium(node);
    const Rgb Le = emittedRadiance(node);
    node.finish();
    if (!Le.isBlack()) {
        c.emission = (c.sigmaT - c.sigmaS) * Le;
        if (!Le.isFinite() || !c.emission.isFinite()) node.fail("the emission overflows");
        if (c.emission.isBlack())
            node.failAt(node.has("temperature") ? "temperature" : "emission",
                        "a medium emits sigma_a Le, and this one absorbs nothing (give it sigma_a, or an albedo below 1)");
    }
    return std::make_unique<HomogeneousMedium>(name, c, phase);
}

Rgb HomogeneousMedium::transmittance(Vec3, Vec3, float tMax, Rng&) const {
    if (std::isinf(tMax)) return {c_.sigmaT.r > 0 ? 0.f : 1.f, c_.sigmaT.g > 0 ? 0.f : 1.f, c_.sigmaT.b > 0 ? 0.f : 1.f};
    return {std::exp(-c_.sigmaT.r * tMax), std::exp(-c_.sigmaT.g * tMax), std::exp(-c_.sigmaT.b * tMax)};
}

}  // namespace spbpm
