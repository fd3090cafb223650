// Mitsuba's `checkerboard`: two colours in squares of half a unit of u and v,
// color0 where u and v (their fractions) are on the same side of 1/2.
#pragma once
#include <algorithm>
#include "core/transform.h"
#include "textures/texture.h"

namespace spbpm {

class CheckerboardTexture final : public Texture {
public:
    CheckerboardTexture(Rgb color0, Rgb color1, const Transform& toUv) : color0_(color0), color1_(color1), toUv_(toUv) {}
    static std::shared_ptr<const Texture> create(const SceneNode& node, ValueRange range);

    Rgb eval(Vec2 uv) const override;
    Rgb mean() const override { return (color0_ + color1_) * 0.5f; }
    float minimumLuminance() const override { return std::min(luminance(color0_), luminance(color1_)); }

private:
    Rgb color0_, color1_;
    Transform toUv_;
};

}  // namespace spbpm
