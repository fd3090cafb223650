#include "lights/environment_map.h"
#include <algorithm>
#include <cmath>
#include "core/scene_node.h"
#include "core/warp.h"

namespace spbpm {
EnvironmentMap::EnvironmentMap(std::shared_ptr<const RgbImage> image, float scale, const Transform& toWorld)
    : image_(std::move(image)), scale_(scale), toWorld_(toWorld), toLocal_(toWorld.inverse()) {
    const int W = image_->width, H = image_->height;
    std::vector<double> rowWeights(static_cast<size_t>(H - 1));
    cells_.reserve(size_t(H - 1));
    double intensity[3] = {0, 0, 0};
    for (int y = 0; y + 1 < H; ++y) {
        std::vector<double> weights(static_cast<size_t>(W));
        const double omega = solidAngle(y);
        for (int x = 0; x < W; ++x) {
            const Rgb corners[4] = {texel(x, y), texel(x + 1, y), texel(x, y + 1), texel(x + 1, y + 1)};
            double brightest = 0;
            for (const Rgb& c : corners) {
                brightest = std::max(brightest, double(luminance(c)));
                intensity[0] += 0.25 * omega * c.r;
                intensity[1] += 0.25 * omega * c.g;
                intensity[2] += 0.25 * omega * c.b;
            }
            weights[size_t(x)] = brightest * omega;
        }
        cells_.emplace_back(weights);
        rowWeights[size_t(y)] = cells_.back().total();
    }
    rows_ = Distribution1D(rowWeights);
    radiantIntensity_ = Rgb(float(intensity[0]), float(intensity[1]), float(intensity[2])) * scale_;
}

// Keys of the `envmap` light:
// | key       | default  | range          | meaning                                                    |
// |-----------|----------|----------------|------------------------------------------------------------|
// | filename  | required |                | a latitude-longitude image (EXR, HDR, PNG, ...), at least 2 rows |
// | scale     | 1        | [0, inf)       | multiplies its radiance                                    |
// | transform | identity | rotations only | turns the map: its +y is the image's top row               |
std::unique_ptr<Light> EnvironmentMap::create(const SceneNode& node) {
    std::shared_ptr<const RgbImage> image = loadImage(node, false, {0, INFINITY});  // light is never negative
    if (image->height < 2) node.failAt("filename", "the map has one row: it needs one at each pole");
    const auto scale = float(node.getNumberIn("scale", 1.0, 0, INFINITY));
    const Transform toWorld = node.getTransform("transform");
    if (const auto stretch = toWorld.similarityScale(); !stretch || std::abs(*stretch - 1) > 1e-5f) node.failAt("transform", "an environment map takes rotations (and mirrors) only");
    node.finish();
    return std::make_unique<EnvironmentMap>(std::move(image), scale, toWorld);
}

double EnvironmentMap::solidAngle(int y) const {
    const double rows = image_->height - 1;
    return (std::cos(M_PI * y / rows) - std::cos(M_PI * (y + 1) / rows)) * 2 * M_PI / image_->width;
}

float EnvironmentMap::cellPdf(size_t x, size_t y) const {
    return float(double(rows_.probability(y)) * cells_[y].probability(x) / solidAngle(int(y)));
}

EnvironmentMap::Cell EnvironmentMap::cellOf(Vec3 local, float& x, float& y) const {
    double turn = std::atan2(double(local.x), -double(local.z)) / (2 * M_PI) - 0.5 / image_->width;
    turn -= std::floor(turn);
    const double theta = std::acos(std::clamp(double(local.y), -1.0, 1.0));
    x = float(turn * image_->width);
    y = float(theta / M_PI * (image_->height - 1));
    return {std::min(int(x), image_->width - 1), std::min(int(y), image_->height - 2)};
}

Rgb EnvironmentMap::Le(Vec3 d) const {
    float x, y;
    const Cell c = cellOf(normalize(toLocal_.vector(d)), x, y);
    const float fx = std::clamp(x - float(c.x), 0.0f, 1.0f), fy = std::clamp(y - float(c.y), 0.0f, 1.0f);
    const Rgb top = texel(c.x, c.y) * (1 - fx) + texel(c.x + 1, c.y) * fx;
    const Rgb bottom = texel(c.x, c.y + 1) * (1 - fx) + texel(c.x + 1, c.y + 1) * fx;
    return (top * (1 - fy) + bottom * fy) * scale_;
}

float EnvironmentMap::pdfDirection(Vec3 d) const {
    float x, y;
    const Cell c = cellOf(normalize(toLocal_.vector(d)), x, y);
    return cellPdf(size_t(c.x), size_t(c.y));
}

Vec3 EnvironmentMap::sampleDirection(Vec2 u, float& pdf) const {
    pdf = 0;
    if (!(rows_.total() > 0)) return {0, 1, 0};
    const size_t row = rows_.sample(u.y), column = cells_[row].sample(u.x);
    const int W = image_->width, rows = image_->height - 1;
    // uniform in solid angle within the cell: phi uniform, cos theta uniform
    const double phi = 2 * M_PI * (double(column) + u.x + 0.5) / W;
    const double cos0 = std::cos(M_PI * double(row) / rows), cos1 = std::cos(M_PI * double(row + 1) / rows);
    const double cosTheta = cos0 + u.y * (cos1 - cos0), sinTheta = std::sqrt(std::max(0.0, 1 - cosTheta * cosTheta));
    const Vec3 local{float(sinTheta * std::sin(phi)), float(cosTheta), float(-sinTheta * std::cos(phi))};
    pdf = cellPdf(column, row);
    return normalize(toWorld_.vector(local));
}

std::optional<LightSample> EnvironmentMap::sampleLi(Vec3 ref, Vec2 u, Vec2) const {
    float pdf;
    const Vec3 wi = sampleDirection(u, pdf);
    if (!(pdf > 0)) return std::nullopt;
    return towardsInfinity(*this, ref, wi, Le(wi), pdf, false);
}

std::optional<EmissionSample> EnvironmentMap::sampleEmission(Vec2 uPosition, Vec2 uDirection, Vec2) const {
    float pdf;
    const Vec3 towardsLight = sampleDirection(uDirection, pdf);
    if (!(pdf > 0)) return std::nullopt;
    const Vec3 d = -towardsLight;
    // Phi = L / (p(w) p(y)), p(y) = 1 / (pi R^2)
    return EmissionSample{originOnDisk(sphere_, d, uPosition), d, Le(towardsLight) * (diskArea(sphere_) / pdf), {},
                          emissionDensity({}, d)};
}

/// Origins uniform on the disk; directions, for forward rays and sampleLi alike, by the map.
EmissionDensity EnvironmentMap::emissionDensity(Vec3, Vec3 w) const {
    const float p = pdfDirection(-w);
    return {1 / diskArea(sphere_), p, p, 1, true};
}

}  // namespace spbpm
