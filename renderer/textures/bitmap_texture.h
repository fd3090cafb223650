// Mitsuba's `bitmap`: an image over the unit square of texture coordinates, u
// along its rows from the left, v down from its top row, looked up at the
// nearest texel or bilinearly between the four round uv (texel centres at
// half-integers), and repeated, mirrored or clamped outside [0, 1]^2.
#pragma once
#include <memory>
#include "core/enum_names.h"
#include "core/transform.h"
#include "textures/image_file.h"
#include "textures/texture.h"

namespace spbpm {

class BitmapTexture final : public Texture {
public:
    enum class Filter { Bilinear, Nearest };
    enum class Wrap { Repeat, Mirror, Clamp };
    static constexpr EnumNames<Filter, 2> kFilterNames{{{{Filter::Bilinear, "bilinear"}, {Filter::Nearest, "nearest"}}}};
    static constexpr EnumNames<Wrap, 3> kWrapNames{{{{Wrap::Repeat, "repeat"}, {Wrap::Mirror, "mirror"}, {Wrap::Clamp, "clamp"}}}};

    BitmapTexture(std::shared_ptr<const RgbImage> image, Filter filter, Wrap wrap, const Transform& toUv)
        : image_(std::move(image)), filter_(filter), wrap_(wrap), toUv_(toUv), mean_(meanOf(*image_)),
          minimumLuminance_(minimumLuminanceOf(*image_)) {}
    static std::shared_ptr<const Texture> create(const SceneNode& node, ValueRange range);

    Rgb eval(Vec2 uv) const override;
    /// Of the bilinear interpolation (a nearest lookup's is zero), through to_uv.
    Vec2 luminanceGradient(Vec2 uv) const override;
    Rgb mean() const override { return mean_; }
    float minimumLuminance() const override { return minimumLuminance_; }

private:
    /// Texel (x, y) of the unbounded plane the wrap mode tiles.
    Rgb texel(int64_t x, int64_t y) const;
    /// Where bilinear interpolation looks: the texel (x0, y0) at the top left
    /// of the four round uv, and the fractions (fx, fy) towards (x0 + 1, y0 + 1).
    struct Footprint {
        int64_t x0, y0;
        float fx, fy;
    };
    Footprint footprint(Vec2 uv) const;

    std::shared_ptr<const RgbImage> image_;
    Filter filter_;
    Wrap wrap_;
    Transform toUv_;
    Rgb mean_;
    float minimumLuminance_;  // interpolation never goes below it
};

}  // namespace spbpm
