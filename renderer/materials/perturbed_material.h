// A BSDF seen through a bent shading frame: what Mitsuba's normalmap and
// bumpmap share (its PerturbedBSDF). The bend gives a normal n in the surface's
// frame B = (s, t, n_b): s along u, t = n_b x s, n_b the shading normal (its
// opposite, with mirrored_back, where the view is behind it: Mitsuba's twosided
// around the map, which flips the frame before the map bends it). Then
//   n is mirrored to (-x, -y, z) where the view lies below it
//     (flip_invalid_normals; Schuessler et al. 2017), and normalized;
//   the nested BSDF sees the frame (s', n x s', n), s' = s made orthogonal to n,
//   and the cosine at n:  f(wo, wi) |wi . ns| = f_nested(wo, wi) |wi . n| G(wi),
//   zero unless wi lies on the same side of n_b and of n;
//   G = 2 / (1 + sqrt(1 + a^2 tan^2 theta_i)), a^2 = min(tan^2 theta_n / 8, 1),
//   angles from n_b: the shadow terminator of Estevez et al. 2019 (shadow_terminator).
// The bent frame depends on the view wo, so f is not symmetric. A forward ray
// arriving from the light knows no view yet: it draws one by the frame unmirrored
// or mirrored, with probability 1/2 each, and keeps it where that is the frame
// the view sees (the two frames' views partition the sphere), so that its weight
// is that of f with the view on the camera's side, as photons evaluate it.
#pragma once
#include <memory>
#include "core/frame.h"
#include "materials/material.h"

namespace spbpm {

class PerturbedMaterial : public Material {
public:
    struct Options {
        bool mirroredBack = false;
        bool flipInvalidNormals = true;
        bool shadowTerminator = true;
        /// The keys both maps take (their tables list them).
        static Options read(const SceneNode& node);
    };
    PerturbedMaterial(std::unique_ptr<Material> bsdf, Options options);

    /// The nested BSDF's, but a Lambertian one is glossy here: f changes with wi.
    Kind kind() const override { return kind_; }
    bool keepsPhoton() const override { return bsdf_->keepsPhoton(); }
    Rgb eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
    float pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
    float importancePdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
    std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u, Transport mode) const override;

protected:
    /// The material of the map's `bsdf`: one of a single part, with a surface;
    /// with a mirrored back, one that does not transmit (both sides of its
    /// frame are then the view's, which the light's side tells forward rays).
    static std::unique_ptr<Material> createBendable(const SceneNode& node, const Options& options);
    /// The bent normal, unnormalized, in the surface's own frame hit.tangentFrame(hit.ns).
    virtual Vec3 perturbation(const SurfaceHit& hit) const = 0;

private:
    /// The surface as the nested BSDF sees it, and what the bent cosine needs.
    struct Bent {
        SurfaceHit hit;     // ns the bent normal (in ng's hemisphere), dpdu along s'
        Vec3 normal, base;  // n and n_b, on the sides they face
        float alpha2;       // the shadow terminator's a^2
        bool keeps(Vec3 wi) const { return dot(wi, base) * dot(wi, normal) > 0; }
        /// |wi . n| G(wi)
        float cosine(Vec3 wi, bool terminator) const;
    };
    Frame baseFrame(const SurfaceHit& hit, Vec3 wo) const;
    bool mirrors(Vec3 n, Vec3 woLocal) const { return options_.flipInvalidNormals && woLocal.z * dot(woLocal, n) <= 0; }
    static Bent bend(const SurfaceHit& hit, const Frame& base, Vec3 n, bool mirrored);
    /// The frame the view wo sees.
    Bent bentFor(const SurfaceHit& hit, Vec3 wo) const;
    /// Whether a forward ray draws its view in one of two frames (then each with probability 1/2).
    bool drawsInTwoFrames(Vec3 n) const { return options_.flipInvalidNormals && (n.x != 0 || n.y != 0); }
    std::optional<BsdfSample> sampleView(const SurfaceHit& hit, Vec3 wi, float uLobe, Vec2 u) const;

    std::unique_ptr<Material> bsdf_;
    Options options_;
    Kind kind_;
};

}  // namespace spbpm
