// No surface at all: rays pass straight through. It marks a medium's boundary.
#pragma once
#include "materials/material.h"

namespace spbpm {

class NullMaterial final : public Material {
public:
    static std::unique_ptr<Material> create(const SceneNode& node);

    Kind kind() const override { return Kind::Null; }
    Rgb eval(const SurfaceHit&, Vec3, Vec3) const override { return Rgb(0); }
    float pdf(const SurfaceHit&, Vec3, Vec3) const override { return 0; }
    std::optional<BsdfSample> sample(const SurfaceHit&, Vec3 wo, float, Vec2, Transport) const override {
        return BsdfSample{-wo, Rgb(1), 1, true};
    }
};

}  // namespace spbpm
