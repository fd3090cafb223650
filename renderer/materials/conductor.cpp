#include "materials/conductor.h"
#include "materials/fresnel.h"
#include "materials/named_conductors.h"
#include "core/scene_node.h"

namespace spbpm {

// Keys of the `conductor` material:
// | key         | default | range       | meaning                                                   |
// |-------------|---------|-------------|-----------------------------------------------------------|
// | reflectance | 1       | [0, 1]      | a colour, or (extension) a texture, multiplying the reflected light |
// | one_sided   | false   | true, false | extension: black from the back (as Mitsuba's)             |
// | material    | none    | Mitsuba's   | extension: a named conductor (Au, Ag, Cu, Al, ...); none: the perfect mirror |
// | eta         | 0       | [0, 100]    | extension: the real part of the index, a colour or texture; instead of material |
// | k           | 1       | [0, 100]    | extension: the imaginary part, a colour or texture; with eta |
std::unique_ptr<Material> Conductor::create(const SceneNode& node) {
    const ConductorReflectance reflection = ConductorReflectance::read(node);
    const bool oneSided = node.getBool("one_sided", false);
    node.finish();
    return std::make_unique<Conductor>(reflection, oneSided);
}

ConductorReflectance ConductorReflectance::read(const SceneNode& node) {
    const RgbTexture rho = readRgbTexture(node.optionalChild("reflectance"), Rgb(1), {0, 1});
    const std::string name = node.getString("material", "none");
    const bool complex = node.has("eta") || node.has("k");
    if (complex && name != "none") node.failAt("material", "give either a material or eta and k, not both");
    if (complex)
        return {rho, true, readRgbTexture(node.optionalChild("eta"), Rgb(0), {0, 100}), readRgbTexture(node.optionalChild("k"), Rgb(1), {0, 100})};
    if (name == "none") return {rho, false, Rgb(0), Rgb(0)};
    const auto it = namedConductors().find(name);
    if (it == namedConductors().end()) node.failAt("material", "'" + name + "' is not one of Mitsuba's named conductors");
    return {rho, true, it->second.eta, it->second.k};
}

Rgb ConductorReflectance::at(const SurfaceHit& hit, float c) const {
    if (!fresnel) return reflectance.eval(hit);
    const Rgb n = eta.eval(hit), kappa = k.eval(hit);
    return reflectance.eval(hit) * Rgb(fresnelConductor(c, n.r, kappa.r), fresnelConductor(c, n.g, kappa.g), fresnelConductor(c, n.b, kappa.b));
}

std::optional<BsdfSample> Conductor::sample(const SurfaceHit& hit, Vec3 wo, float, Vec2, Transport) const {
    if (oneSided_ && seenFromBack(hit, wo)) return std::nullopt;
    return BsdfSample{reflect(wo, hit.ns), reflection_.at(hit, dot(wo, hit.ns)), 1, true};
}

}  // namespace spbpm
