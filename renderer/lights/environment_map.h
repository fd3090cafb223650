// Mitsuba's `envmap`: light from every direction, read from a latitude-longitude
// image. In the map's own frame (its to_world turns it) the direction
// v = (sin theta sin phi, cos theta, -sin theta cos phi) sees the image at
//   x = W (phi / 2 pi) - 1/2 (wrapping round),  y = (H - 1) theta / pi,
// bilinearly between texels: the first row lies at the pole +y, the last at -y,
// and texel centres run round at half-integers, exactly as Mitsuba 3 looks it up.
// Directions are drawn by the image's cells: a cell between four texels is chosen
// in proportion to its brightest corner times its solid angle, then uniformly in
// solid angle within it, so every direction with light has a density, and
// forward rays reach wherever the map shines.
#pragma once
#include <vector>
#include "core/distribution.h"
#include "core/transform.h"
#include "lights/infinite_lights.h"
#include "textures/image_file.h"

namespace spbpm {

class EnvironmentMap final : public EnvironmentLight {
public:
    EnvironmentMap(std::shared_ptr<const RgbImage> image, float scale, const Transform& toWorld);
    static std::unique_ptr<Light> create(const SceneNode& node);

    Rgb Le(Vec3 d) const override;
    float pdfDirection(Vec3 d) const override;
    std::optional<LightSample> sampleLi(Vec3 ref, Vec2 u, Vec2 uPrimitive) const override;
    std::optional<EmissionSample> sampleEmission(Vec2 uPosition, Vec2 uDirection, Vec2 uPrimitive) const override;
    EmissionDensity emissionDensity(Vec3 n, Vec3 w) const override;
    Rgb power() const override { return radiantIntensity_ * diskArea(sphere_); }

    /// A direction drawn towards the map (towards the light), with its density.
    Vec3 sampleDirection(Vec2 u, float& pdf) const;

private:
    struct Cell {
        int x, y;  // its corner texels: x and x + 1 (round), y and y + 1
    };
    /// The cell a direction in the map's frame falls in, and where in it (x, y continuous).
    Cell cellOf(Vec3 local, float& x, float& y) const;
    double solidAngle(int y) const;  // of a cell of row y
    /// The density of the directions of cell (x, y): its probability over its solid angle.
    float cellPdf(size_t x, size_t y) const;
    Rgb texel(int x, int y) const { return image_->at(((x % image_->width) + image_->width) % image_->width, y); }

    std::shared_ptr<const RgbImage> image_;
    float scale_;
    Transform toWorld_, toLocal_;
    Distribution1D rows_;                // the cells' rows, by their weights' sums
    std::vector<Distribution1D> cells_;  // within each row
    Rgb radiantIntensity_;               // the integral of Le over the sphere
};

}  // namespace spbpm
