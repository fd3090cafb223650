// Textures: colours that vary over a surface with its texture coordinates (the
// hit's uv), as Mitsuba's `bitmap` and `checkerboard`; and the colour parameter
// of a material, which is a constant or a texture.
#pragma once
#include <algorithm>
#include <memory>
#include <optional>
#include "core/rgb.h"
#include "core/vector.h"
#include "geometry/surface_hit.h"
#include "textures/image_file.h"

namespace spbpm {

class SceneNode;

class Texture {
public:
    virtual ~Texture() = default;
    /// The colour at texture coordinates uv.
    virtual Rgb eval(Vec2 uv) const = 0;
    /// Its mean over the unit square of uv (Mitsuba's Texture::mean, for sampling weights).
    virtual Rgb mean() const = 0;
    /// The smallest luminance it takes anywhere.
    virtual float minimumLuminance() const = 0;
    /// d luminance / d(u, v) at uv, a height field's slopes (Mitsuba's
    /// eval_1_grad); zero for a piecewise constant texture.
    virtual Vec2 luminanceGradient(Vec2) const { return {}; }
};

/// A material's colour parameter: a constant, or a texture looked up at each hit.
class RgbTexture {
public:
    RgbTexture(Rgb constant = Rgb(0)) : constant_(constant) {}  // NOLINT: a colour is a constant texture
    explicit RgbTexture(std::shared_ptr<const Texture> texture) : texture_(std::move(texture)) {}

    Rgb eval(const SurfaceHit& hit) const { return at(hit.uv); }
    Rgb at(Vec2 uv) const { return texture_ ? texture_->eval(uv) : constant_; }
    /// A weight at the hit: the luminance (Mitsuba's eval_1) clamped to [0, 1].
    float fractionAt(const SurfaceHit& hit) const { return std::clamp(luminance(eval(hit)), 0.0f, 1.0f); }
    /// The slopes of its luminance at the hit, over (u, v).
    Vec2 luminanceGradient(const SurfaceHit& hit) const { return texture_ ? texture_->luminanceGradient(hit.uv) : Vec2{}; }
    Rgb mean() const { return texture_ ? texture_->mean() : constant_; }
    bool isConstant() const { return !texture_; }
    /// The texture, or nullptr for a constant.
    const std::shared_ptr<const Texture>& texture() const { return texture_; }
    float minimumLuminance() const { return texture_ ? texture_->minimumLuminance() : luminance(constant_); }

private:
    Rgb constant_;
    std::shared_ptr<const Texture> texture_;
};

/// Reads a colour parameter from its value in the scene file (the plugin's
/// optionalChild of the key): absent, the fallback; a number or [r, g, b], a
/// constant; a mapping, a texture of the `type:` it names. Every value, a
/// texture's texels included, must lie in range.
RgbTexture readRgbTexture(const std::optional<SceneNode>& value, Rgb fallback, ValueRange range);

using TextureFactory = std::shared_ptr<const Texture> (*)(const SceneNode&, ValueRange);
/// The registry of texture `type:` names: nullptr for an unknown type.
TextureFactory findTextureFactory(const std::string& type);

}  // namespace spbpm
