#include "materials/perturbed_material.h"
#include <algorithm>
#include <cmath>
#include "core/scene_node.h"
#include "core/warp.h"

namespace spbpm {

PerturbedMaterial::PerturbedMaterial(std::unique_ptr<Material> bsdf, Options options)
    : bsdf_(std::move(bsdf)), options_(options),
      kind_(bsdf_->kind() == Kind::Diffuse ? Kind::Glossy : bsdf_->kind()) {}

PerturbedMaterial::Options PerturbedMaterial::Options::read(const SceneNode& node) {
    Options options;
    options.mirroredBack = node.getBool("mirrored_back", false);
    options.flipInvalidNormals = node.getBool("flip_invalid_normals", true);
    options.shadowTerminator = node.getBool("shadow_terminator", true);
    return options;
}

std::unique_ptr<Material> PerturbedMaterial::createBendable(const SceneNode& node, const Options& options) {
    const std::string type = node.isMap() && node.has("type") ? node.getString("type") : "";
    if (options.mirroredBack && (type == "dielectric" || type == "thindielectric" || type == "roughdielectric"))
        node.failAt("type", "a mirrored back needs a BSDF that reflects only, not '" + type + "' (Mitsuba's twosided takes none that transmits)");
    std::unique_ptr<Material> bsdf = createMaterial(node);
    if (bsdf->kind() == Kind::Mixed || bsdf->isNull() || dynamic_cast<const PerturbedMaterial*>(bsdf.get()))
        node.failAt("type", "spbpm bends the frame of a BSDF of one part only (not plastic, mask, a blend of a smooth BSDF, "
                            "null, another normalmap or bumpmap)");
    return bsdf;
}

Frame PerturbedMaterial::baseFrame(const SurfaceHit& hit, Vec3 wo) const {
    Frame base = hit.tangentFrame(hit.ns);
    if (options_.mirroredBack && dot(wo, hit.ns) < 0) base.n = -base.n;
    return base;
}

PerturbedMaterial::Bent PerturbedMaterial::bend(const SurfaceHit& hit, const Frame& base, Vec3 n, bool mirrored) {
    if (mirrored) n = Vec3(-n.x, -n.y, n.z);
    const float len2 = lengthSquared(n);
    n = len2 > 0 && std::isfinite(len2) ? n / std::sqrt(len2) : Vec3(0, 0, 1);
    Vec3 s = Vec3(1, 0, 0) - n * n.x;  // Gram-Schmidt: the base's s, made orthogonal to n
    const float sLen2 = lengthSquared(s);
    s = sLen2 > 0 ? s / std::sqrt(sLen2) : Vec3(0, 1, 0);
    Bent b;
    b.hit = hit;
    b.normal = base.toWorld(n);
    b.base = base.n;
    b.hit.ns = faceForward(b.normal, hit.ng);
    b.hit.dpdu = base.toWorld(s);
    const float z2 = n.z * n.z;
    b.alpha2 = z2 > 0 ? std::min(0.125f * (1 - z2) / z2, 1.0f) : 1.0f;
    return b;
}

float PerturbedMaterial::Bent::cosine(Vec3 wi, bool terminator) const {
    const float c = std::abs(dot(wi, normal));
    if (!terminator) return c;
    const float z = dot(wi, base), z2 = z * z;
    if (!(z2 > 0)) return 0;
    return c * 2 / (1 + std::sqrt(1 + alpha2 * (1 - z2) / z2));
}

PerturbedMaterial::Bent PerturbedMaterial::bentFor(const SurfaceHit& hit, Vec3 wo) const {
    const Frame base = baseFrame(hit, wo);
    const Vec3 n = perturbation(hit);
    return bend(hit, base, n, mirrors(n, base.toLocal(wo)));
}

Rgb PerturbedMaterial::eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    const Bent b = bentFor(hit, wo);
    const float cosShading = std::abs(dot(wi, hit.ns));
    if (!b.keeps(wi) || !(cosShading > 0)) return Rgb(0);
    return bsdf_->eval(b.hit, wo, wi) * (b.cosine(wi, options_.shadowTerminator) / cosShading);
}

float PerturbedMaterial::pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    const Bent b = bentFor(hit, wo);
    return b.keeps(wi) ? bsdf_->pdf(b.hit, wo, wi) : 0;
}

// The density of sampleView: the view v's own frame, drawn with its probability.
float PerturbedMaterial::importancePdf(const SurfaceHit& hit, Vec3 wi, Vec3 v) const {
    const Frame base = baseFrame(hit, wi);
    const Vec3 n = perturbation(hit);
    const bool twoFrames = drawsInTwoFrames(n);
    const Bent b = bend(hit, base, n, twoFrames && mirrors(n, base.toLocal(v)));
    return b.keeps(wi) ? bsdf_->pdf(b.hit, wi, v) * (twoFrames ? 0.5f : 1.0f) : 0;
}

std::optional<BsdfSample> PerturbedMaterial::sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u, Transport mode) const {
    if (mode == Transport::Importance) return sampleView(hit, wo, uLobe, u);
    const Bent b = bentFor(hit, wo);
    auto s = bsdf_->sample(b.hit, wo, uLobe, u, mode);
    if (!s || !b.keeps(s->wi)) return std::nullopt;
    // the nested weight has the cosine at n already
    if (options_.shadowTerminator) s->weight *= b.cosine(s->wi, true) / std::abs(dot(s->wi, b.normal));
    return s;
}

// wi is the light's side; the view v is drawn. The weight is f(v, wi) |v . ns| / pdf(v).
std::optional<BsdfSample> PerturbedMaterial::sampleView(const SurfaceHit& hit, Vec3 wi, float uLobe, Vec2 u) const {
    // No BSDF of a twosided transmits, so the view lies on the light's side there.
    const Frame base = baseFrame(hit, wi);
    const Vec3 n = perturbation(hit);
    const bool twoFrames = drawsInTwoFrames(n);
    const bool mirrored = twoFrames && chooseFirst(0.5f, uLobe);
    const Bent b = bend(hit, base, n, mirrored);
    auto s = bsdf_->sample(b.hit, wi, uLobe, u, Transport::Importance);
    if (!s || !b.keeps(wi)) return std::nullopt;
    const Vec3 v = s->wi;
    if (twoFrames && mirrors(n, base.toLocal(v)) != mirrored) return std::nullopt;  // the view sees the other frame
    const float cosBentView = std::abs(dot(v, b.normal)), cosShading = std::abs(dot(wi, hit.ns));
    if (!(cosBentView > 0) || !(cosShading > 0)) return std::nullopt;
    const float probability = twoFrames ? 0.5f : 1.0f;
    s->weight *= b.cosine(wi, options_.shadowTerminator) / cosShading * (std::abs(dot(v, hit.ns)) / cosBentView) / probability;
    s->pdf *= probability;
    return s;
}

}  // namespace spbpm
