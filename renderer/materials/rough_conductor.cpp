#include "materials/rough_conductor.h"
#include "core/scene_node.h"

namespace spbpm {

// Keys of the `roughconductor` material:
// | key          | default  | range         | meaning                                              |
// |--------------|----------|---------------|------------------------------------------------------|
// | distribution | beckmann | beckmann, ggx | the microfacet normal distribution                   |
// | alpha        | 0.1      | [0, 4]        | its roughness (the RMS slope for Beckmann), or a texture of it; at least 1e-4 |
// | alpha_u      | 0.1      | [0, 4]        | instead of alpha: the roughness along the surface's u direction, a number or texture |
// | alpha_v      | 0.1      | [0, 4]        | with alpha_u: the roughness along v                  |
// | reflectance  | 1        | [0, 1]        | a colour or texture multiplying the reflected light  |
// | material     | none     | Mitsuba's     | a named conductor (Au, Ag, Cu, Al, ...); none: every microfacet a perfect mirror |
// | eta          | 0        | [0, 100]      | the real part of the index, a colour or texture; instead of material |
// | k            | 1        | [0, 100]      | the imaginary part, a colour or texture; with eta   |
// | one_sided    | false    | true, false   | black from the back (as Mitsuba's)                   |
std::unique_ptr<Material> RoughConductor::create(const SceneNode& node) {
    Roughness roughness = Roughness::read(node);
    const ConductorReflectance reflection = ConductorReflectance::read(node);
    const bool oneSided = node.getBool("one_sided", false);
    node.finish();
    return std::make_unique<RoughConductor>(std::move(roughness), reflection, oneSided);
}

Rgb RoughConductor::eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    if (!reflectsBetween(hit, wo, wi, oneSided_)) return Rgb(0);
    const Frame frame = frameFacing(hit, wo);
    const MicrofacetDistribution distribution = distributionAt(hit);
    const Vec3 o = frame.toLocal(wo), i = frame.toLocal(wi), m = normalize(o + i);
    const float value = distribution.D(m) * distribution.G(o, i, m) / (4 * o.z * i.z);
    return reflection_.at(hit, dot(o, m)) * value;
}

float RoughConductor::pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    if (!reflectsBetween(hit, wo, wi, oneSided_)) return 0;
    const Frame frame = frameFacing(hit, wo);
    const MicrofacetDistribution distribution = distributionAt(hit);
    const Vec3 o = frame.toLocal(wo), i = frame.toLocal(wi), m = normalize(o + i);
    // The mirror direction's density: p(m) / (4 |wi . m|).
    return distribution.pdfVisible(o, m) / (4 * dot(i, m));
}

std::optional<BsdfSample> RoughConductor::sample(const SurfaceHit& hit, Vec3 wo, float, Vec2 u, Transport) const {
    if (oneSided_ && seenFromBack(hit, wo)) return std::nullopt;
    const Frame frame = frameFacing(hit, wo);
    const MicrofacetDistribution distribution = distributionAt(hit);
    const Vec3 o = frame.toLocal(wo);
    if (!(o.z > 0)) return std::nullopt;
    const Vec3 m = distribution.sampleVisible(o, u), i = reflect(o, m);
    const Vec3 wi = frame.toWorld(i);
    if (!(i.z > 0) || !sameSide(hit, wo, wi)) return std::nullopt;
    // f cos_i / pdf = F D G / (4 cos_o) / (G1(wo) (wo . m) D / cos_o / (4 wi . m)) = F G1(wi)
    const float pdf = distribution.pdfVisible(o, m) / (4 * dot(i, m));
    return BsdfSample{wi, reflection_.at(hit, dot(o, m)) * distribution.G1(i, m), pdf, false};
}

}  // namespace spbpm
