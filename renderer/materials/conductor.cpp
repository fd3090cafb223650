#include "materials/conductor.h"
#include "materials/fresnel.h"
#include "materials/named_conductors.h"
#include "core/scene_node.h"

namespace spbpm {

// Keys of the `conductor` material:
// | key         | default | range       | meaning                                                   |
// |-------------|---------|-------------|-----------------------------------------------------------|
// | reflectance | 1       | [0, 1]      | a colour multiplying the reflected light                  |
// | one_sided   | false   | true, false | extension: black from the back (as Mitsuba's)             |
// | material    | none    | Mitsuba's   | extension: a named conductor (Au, Ag, Cu, Al, ...); none: the perfect mirror |
// | eta         | 0       | [0, 100]    | extension: the real part of the index, a colour; instead of material |
// | k           | 1       | [0, 100]    | extension: the imaginary part, a colour; with eta          |
std::unique_ptr<Material> Conductor::create(const SceneNode& node) {
    Rgb rho = node.getRgbIn("reflectance", Rgb(1), 0.0f, 1.0f);
    const bool oneSided = node.getBool("one_sided", false);
    const std::string name = node.getString("material", "none");
    const bool complex = node.has("eta") || node.has("k");
    if (complex && name != "none") node.failAt("material", "give either a material or eta and k, not both");
    std::unique_ptr<Material> m;
    if (complex) {
        m = std::make_unique<Conductor>(rho, node.getRgbIn("eta", Rgb(0), 0, 100), node.getRgbIn("k", Rgb(1), 0, 100), oneSided);
    } else if (name != "none") {
        const auto it = namedConductors().find(name);
        if (it == namedConductors().end()) node.failAt("material", "'" + name + "' is not one of Mitsuba's named conductors");
        m = std::make_unique<Conductor>(rho, it->second.eta, it->second.k, oneSided);
    } else {
        m = std::make_unique<Conductor>(rho, oneSided);
    }
    node.finish();
    return m;
}

std::optional<BsdfSample> Conductor::sample(const SurfaceHit& hit, Vec3 wo, float, Vec2, Transport) const {
    if (oneSided_ && seenFromBack(hit, wo)) return std::nullopt;
    Rgb weight = reflectance_;
    if (fresnel_) {
        const float c = dot(wo, hit.ns);
        weight = weight * Rgb(fresnelConductor(c, eta_.r, k_.r), fresnelConductor(c, eta_.g, k_.g), fresnelConductor(c, eta_.b, k_.b));
    }
    return BsdfSample{reflect(wo, hit.ns), weight, 1, true};
}

}  // namespace spbpm
