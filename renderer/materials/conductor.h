// A smooth mirror whose reflectance multiplies the reflected light; on both
// sides, or on the front only when one-sided.
#pragma once
#include "materials/material.h"

namespace spbpm {

class Conductor final : public Material {
public:
    explicit Conductor(Rgb reflectance, bool oneSided = false) : reflectance_(reflectance), oneSided_(oneSided) {}
    static std::unique_ptr<Material> create(const SceneNode& node);

    Kind kind() const override { return Kind::Specular; }
    Rgb eval(const SurfaceHit&, Vec3, Vec3) const override { return Rgb(0); }
    float pdf(const SurfaceHit&, Vec3, Vec3) const override { return 0; }
    std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float, Vec2, Transport) const override {
        if (oneSided_ && seenFromBack(hit, wo)) return std::nullopt;
        return BsdfSample{reflect(wo, hit.ns), reflectance_, 1, true};
    }

private:
    Rgb reflectance_;
    bool oneSided_;
};

}  // namespace spbpm
