// A ball of radius 1 at the origin that absorbs sigma_a = 1.5 and emits
// Le = (1, 0.6, 0.3), seen from (0, 0, 4): a ray whose chord through it is l sees
// Le (1 - exp(-sigma_a l)) exactly. The emitting-media test and bench check
// every integrator against it.
#pragma once
#include <cmath>
#include <string>
#include <vector>
#include "scene/scene.h"

namespace spbpm::glowing_ball {

inline constexpr float kSigmaA = 1.5f;
inline constexpr Rgb kLe{1, 0.6f, 0.3f};

/// The scene at size x size pixels.
inline std::string sceneText(int size) {
    const std::string n = std::to_string(size);
    return "camera: {fov: 30, look_at: {origin: [0, 0, 4], target: [0, 0, 0], up: [0, 1, 0]}}\n"
           "film: {width: " + n + ", height: " + n + "}\n"
           "materials: {nothing: {type: null}}\n"
           "media: {glow: {type: homogeneous, sigma_a: 1.5, sigma_s: 0, emission: [1, 0.6, 0.3]}}\n"
           "shapes: [{name: ball, type: sphere, material: nothing, interior: glow}]\n";
}

/// The exact luminance of each block x block square of pixels (row-major), by
/// sub x sub rays through each pixel (the box filter's uniform footprint).
inline std::vector<double> exactBlocks(const Scene& scene, int block, int sub = 16) {
    const int w = scene.film.width, h = scene.film.height, bx = (w + block - 1) / block;
    std::vector<double> exact(size_t(bx) * size_t((h + block - 1) / block), 0), pixels(exact.size(), 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double sum = 0;
            for (int s = 0; s < sub * sub; ++s) {
                const Ray r = scene.camera.generateRay(float(x) + (float(s % sub) + 0.5f) / float(sub),
                                                       float(y) + (float(s / sub) + 0.5f) / float(sub));
                const Vec3 d = normalize(r.d);
                const double b = dot(r.o, d), disc = b * b - (dot(r.o, r.o) - 1);
                const double chord = disc > 0 ? 2 * std::sqrt(disc) : 0;
                sum += double(luminance(kLe)) * (1 - std::exp(-double(kSigmaA) * chord));
            }
            const size_t i = size_t(y / block) * size_t(bx) + size_t(x / block);
            exact[i] += sum / (sub * sub);
            pixels[i] += 1;
        }
    for (size_t i = 0; i < exact.size(); ++i) exact[i] /= pixels[i];
    return exact;
}

}  // namespace spbpm::glowing_ball
