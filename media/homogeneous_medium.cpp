#include "media/homogeneous_medium.h"
#include <cmath>
#include "core/scene_node.h"

namespace spbpm {

HomogeneousMedium::HomogeneousMedium(std::string name, MediumCoefficients c, PhaseFunction phase)
    : Medium(std::move(name), phase, c.sigmaT.r == c.sigmaT.g && c.sigmaT.g == c.sigmaT.b), c_(c) {}

// Keys of the `homogeneous` medium:
// | key     | default   | range         | meaning                                   |
// |---------|-----------|---------------|-------------------------------------------|
// | sigma_t | 1         | [0, inf)      | extinction, a colour; with albedo         |
// | albedo  | 1         | [0, 1]        | a colour: sigma_s = albedo * sigma_t      |
// | sigma_a | 0         | [0, inf)      | absorption, a colour; instead of sigma_t  |
// | sigma_s | 0         | [0, inf)      | scattering, a colour; instead of albedo   |
// | scale   | 1         | [0, inf)      | multiplies sigma_t and sigma_s            |
// | phase   | isotropic | isotropic, hg | the phase function, a mapping with a type |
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
    node.finish();
    return std::make_unique<HomogeneousMedium>(name, c, phase);
}

Rgb HomogeneousMedium::transmittance(Vec3, Vec3, float tMax, Rng&) const {
    if (std::isinf(tMax)) return {c_.sigmaT.r > 0 ? 0.f : 1.f, c_.sigmaT.g > 0 ? 0.f : 1.f, c_.sigmaT.b > 0 ? 0.f : 1.f};
    return {std::exp(-c_.sigmaT.r * tMax), std::exp(-c_.sigmaT.g * tMax), std::exp(-c_.sigmaT.b * tMax)};
}

}  // namespace spbpm
