#include "materials/rough_plastic.h"
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <tuple>
#include "core/quadrature.h"
#include "core/scene_node.h"
#include "core/warp.h"
#include "materials/fresnel.h"

namespace spbpm {
namespace {

/// The mean, over the normals visible from cosine mu, of what the coat of index
/// eta sends on without masking: (1 - F) G1(wt) refracted, or F G1(wr) reflected.
double coatAverage(const MicrofacetDistribution& d, float eta, float mu, bool transmitted) {
    // 32^2 nodes: 128^2 (Mitsuba's choice under total internal reflection) moves
    // the internal reflectance by less than 2e-4.
    static const Quadrature q = gaussLegendre(32);
    const Vec3 wi{std::sqrt(std::max(0.0f, 1 - mu * mu)), 0, mu};
    double sum = 0;
    for (size_t a = 0; a < q.nodes.size(); ++a)
        for (size_t b = 0; b < q.nodes.size(); ++b) {
            const Vec2 u{float(0.5 * (q.nodes[a] + 1)), float(0.5 * (q.nodes[b] + 1))};
            const Vec3 m = d.sampleVisible(wi, u);
            const float F = fresnelDielectric(dot(wi, m), eta);
            double value = 0;
            if (!transmitted) {
                const Vec3 wr = reflect(wi, m);
                if (wr.z > 0) value = F * d.G1(wr, m);
            } else if (auto t = refract(wi, m, eta); t && t->wt.z < 0) {
                value = (1 - F) * d.G1(t->wt, m);
            }
            sum += value * q.weights[a] * q.weights[b] / 4;
        }
    return sum;
}

/// The cosines of the table: k / 63, the first kept off 0.
float tableCosine(int k) { return std::max(1e-6f, float(k) / float(RoughPlastic::kTableSize - 1)); }

}  // namespace

RoughPlastic::CoatTables RoughPlastic::coatTables(const MicrofacetDistribution& distribution, float eta) {
    // Materials of the same coat share its tables: each takes a few hundred ms.
    static std::mutex mutex;
    static std::map<std::tuple<int, float, float>, CoatTables> cache;
    const std::lock_guard<std::mutex> lock(mutex);
    const auto key = std::make_tuple(int(distribution.type()), distribution.alphaU(), eta);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
    CoatTables tables;
    double internal = 0;
    for (int k = 0; k < kTableSize; ++k) {
        const float mu = tableCosine(k);
        tables.transmittance[size_t(k)] = float(coatAverage(distribution, eta, mu, true));
        internal += coatAverage(distribution, 1 / eta, mu, false) * mu;
    }
    tables.internalReflectance = float(2 * internal / kTableSize);
    return cache.emplace(key, tables).first->second;
}

RoughPlastic::RoughPlastic(MicrofacetDistribution distribution, const Layers& layers, bool oneSided)
    : MicrofacetMaterial(distribution), distribution_(distribution), layers_(layers), oneSided_(oneSided), coat_(coatTables(distribution, layers.eta)),
      specularWeight_(layers.specularWeight()) {}

// Keys of the `roughplastic` material:
// | key                  | default  | range         | meaning                                               |
// |----------------------|----------|---------------|-------------------------------------------------------|
// | distribution         | beckmann | beckmann, ggx | the coat's microfacet normal distribution             |
// | alpha                | 0.1      | [0, 4]        | its roughness (the RMS slope for Beckmann); at least 1e-4 |
// | ior                  | 1.49     | [0.001, 1000] | the coat's index of refraction (polypropylene)        |
// | ext_ior              | 1        | [0.001, 1000] | the index outside; must differ from ior               |
// | diffuse_reflectance  | 0.5      | [0, 1]        | a colour or texture: the base's reflectance           |
// | specular_reflectance | 1        | [0, 1]        | a colour or texture multiplying the coat's reflection |
// | nonlinear            | false    | true, false   | the base's colour also darkens its internal bounces (Mitsuba's) |
// | one_sided            | false    | true, false   | black from the back (as Mitsuba's)                    |
std::unique_ptr<Material> RoughPlastic::create(const SceneNode& node) {
    const MicrofacetDistribution distribution = MicrofacetDistribution::read(node);
    const PlasticLayers layers = PlasticLayers::read(node);
    const bool oneSided = node.getBool("one_sided", false);
    node.finish();
    return std::make_unique<RoughPlastic>(distribution, layers, oneSided);
}

float RoughPlastic::coatTransmittance(float mu) const {
    const float x = std::clamp(mu, 0.0f, 1.0f) * float(kTableSize - 1);
    const int k = std::min(int(x), kTableSize - 2);
    const float t = x - float(k);
    return (1 - t) * coat_.transmittance[size_t(k)] + t * coat_.transmittance[size_t(k) + 1];
}

float RoughPlastic::coatProbability(float cosO) const {
    const float t = coatTransmittance(cosO), coat = (1 - t) * specularWeight_, base = t * (1 - specularWeight_);
    return coat + base > 0 ? coat / (coat + base) : 0;
}

Rgb RoughPlastic::evalLocal(const SurfaceHit& hit, Vec3 o, Vec3 i) const {
    const Vec3 m = normalize(o + i);
    const float F = fresnelDielectric(dot(o, m), layers_.eta);
    const float coat = F * distribution_.D(m) * distribution_.G(o, i, m) / (4 * o.z * i.z);
    return layers_.specular.eval(hit) * coat + layers_.base(hit, coat_.internalReflectance) * (coatTransmittance(o.z) * coatTransmittance(i.z));
}

float RoughPlastic::pdfLocal(Vec3 o, Vec3 i) const {
    const float p = coatProbability(o.z);
    const Vec3 m = normalize(o + i);
    return p * distribution_.pdfVisible(o, m) / (4 * dot(i, m)) + (1 - p) * cosineHemispherePdf(i.z);
}

Rgb RoughPlastic::eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    if (!reflectsBetween(hit, wo, wi, oneSided_)) return Rgb(0);
    const Frame frame(faceForward(hit.ns, wo));
    return evalLocal(hit, frame.toLocal(wo), frame.toLocal(wi));
}

float RoughPlastic::pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    if (!reflectsBetween(hit, wo, wi, oneSided_)) return 0;
    const Frame frame(faceForward(hit.ns, wo));
    return pdfLocal(frame.toLocal(wo), frame.toLocal(wi));
}

std::optional<BsdfSample> RoughPlastic::sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u, Transport) const {
    if (oneSided_ && seenFromBack(hit, wo)) return std::nullopt;
    const Frame frame(faceForward(hit.ns, wo));
    const Vec3 o = frame.toLocal(wo);
    if (!(o.z > 0)) return std::nullopt;
    const Vec3 i = uLobe < coatProbability(o.z) ? reflect(o, distribution_.sampleVisible(o, u)) : sampleCosineHemisphere(u);
    const Vec3 wi = frame.toWorld(i);
    if (!(i.z > 0) || !sameSide(hit, wo, wi)) return std::nullopt;
    const float pdf = pdfLocal(o, i);
    if (!(pdf > 0)) return std::nullopt;
    return BsdfSample{wi, evalLocal(hit, o, i) * (i.z / pdf), pdf, false};
}

}  // namespace spbpm
