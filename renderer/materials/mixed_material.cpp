#include "materials/mixed_material.h"
#include "core/warp.h"

namespace spbpm {

bool hasDensity(const Material& material) {
    switch (material.kind()) {
        case Material::Kind::Diffuse:
        case Material::Kind::Glossy: return true;
        case Material::Kind::Specular:
        case Material::Kind::Null: return false;
        case Material::Kind::Mixed: return hasDensity(*static_cast<const MixedMaterial&>(material).parts()[1]);
    }
    return false;
}

bool MixedMaterial::keepsPhoton() const {
    const auto p = parts();
    return p[0]->keepsPhoton() || p[1]->keepsPhoton();
}

Material::Part MixedMaterial::choosePart(const SurfaceHit& hit, Vec3 wo, float u) const {
    const Parts parts = partsAt(hit, wo);
    const WeightedPart& chosen = parts[chooseFirst(parts[0].probability, u) ? 0 : 1];
    const Part inner = chosen.material->choosePart(hit, wo, u);  // a mixed part picks again
    return {inner.material, inner.weight * chosen.scale / chosen.probability};
}

Rgb MixedMaterial::eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    const WeightedPart part = partsAt(hit, wo)[1];
    return part.scale > 0 ? part.material->eval(hit, wo, wi) * part.scale : Rgb(0);
}

float MixedMaterial::pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    const WeightedPart part = partsAt(hit, wo)[1];
    return part.probability > 0 ? part.material->pdf(hit, wo, wi) * part.probability : 0;
}

std::optional<BsdfSample> MixedMaterial::sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u, Transport mode) const {
    const Parts parts = partsAt(hit, wo);
    const WeightedPart& chosen = parts[chooseFirst(parts[0].probability, uLobe) ? 0 : 1];
    auto s = chosen.material->sample(hit, wo, uLobe, u, mode);
    if (!s) return std::nullopt;
    s->weight *= chosen.scale / chosen.probability;
    s->pdf *= chosen.probability;
    return s;
}

}  // namespace spbpm
