// What Mitsuba's two plastics, smooth and rough, share: a diffuse base under a
// dielectric coat, their colours, and the light the base sends out through it.
#pragma once
#include "core/rgb.h"
#include "geometry/surface_hit.h"
#include "textures/texture.h"

namespace spbpm {

class SceneNode;

struct PlasticLayers {
    float eta;  // the coat's index over the outside's
    RgbTexture diffuse, specular;
    bool nonlinear = false;  // the base's colour also darkens its internal bounces

    /// ior, ext_ior, diffuse_reflectance, specular_reflectance and nonlinear.
    static PlasticLayers read(const SceneNode& node);
    /// The share of samples that go to the coat's reflection before its Fresnel
    /// factor: mean specular / (mean diffuse + mean specular), each the mean of
    /// its channels over the texture (Mitsuba's specular sampling weight).
    float specularWeight() const;
    /// The base's light after all its bounces under a coat that reflects R of
    /// it back down, per solid angle: diffuse / (1 - R [diffuse, when nonlinear]) / (pi eta^2).
    Rgb base(const SurfaceHit& hit, float internalReflectance) const;
};

}  // namespace spbpm
