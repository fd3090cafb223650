// Procedural noise for the grid generators (spbpm-make-smoke,
// spbpm-make-sparse): gradient noise over a hashed integer lattice and its
// fractal sum, so that the same seed gives the same file on any machine.
#pragma once
#include <cmath>
#include <cstdint>

namespace spbpm::noise {

struct P3 {
    double x, y, z;
};
inline P3 operator+(P3 a, P3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline P3 operator*(double s, P3 a) { return {s * a.x, s * a.y, s * a.z}; }

/// A 64-bit finaliser (splitmix64): every input bit affects every output bit.
inline std::uint64_t mix(std::uint64_t h) {
    h += 0x9e3779b97f4a7c15ull;
    h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
    h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
    return h ^ (h >> 31);
}

inline std::uint64_t hashLattice(std::int64_t i, std::int64_t j, std::int64_t k, std::uint64_t seed) {
    return mix(mix(mix(mix(seed) ^ std::uint64_t(i)) ^ std::uint64_t(j)) ^ std::uint64_t(k));
}

/// Perlin's gradient noise: at each lattice point one of the 12 cube-edge gradients,
/// blended with the quintic fade 6t^5 - 15t^4 + 10t^3. Zero at lattice points, in about [-1, 1].
inline double gradientNoise(P3 p, std::uint64_t seed) {
    static constexpr int kGradients[12][3] = {{1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1}, {-1, 0, 1},
                                              {1, 0, -1}, {-1, 0, -1}, {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}};
    const double fi = std::floor(p.x), fj = std::floor(p.y), fk = std::floor(p.z);
    const double f[3] = {p.x - fi, p.y - fj, p.z - fk};
    auto fade = [](double t) { return t * t * t * (t * (t * 6 - 15) + 10); };
    double result = 0;
    for (int c = 0; c < 8; ++c) {
        const int corner[3] = {c & 1, (c >> 1) & 1, (c >> 2) & 1};
        const int* g = kGradients[hashLattice(std::int64_t(fi) + corner[0], std::int64_t(fj) + corner[1],
                                              std::int64_t(fk) + corner[2], seed) % 12];
        double weight = 1, dotGrad = 0;
        for (int a = 0; a < 3; ++a) {
            const double d = f[a] - corner[a];
            dotGrad += g[a] * d;
            weight *= corner[a] ? fade(f[a]) : 1 - fade(f[a]);
        }
        result += weight * dotGrad;
    }
    return result;
}

/// Fractal Brownian motion: sum over octaves o of 2^-o noise(2^o p), divided by the
/// sum of the weights.
inline double fbm(P3 p, std::uint64_t seed, int octaves = 5) {
    double sum = 0, weight = 1, weights = 0;
    for (int o = 0; o < octaves; ++o, weight *= 0.5, p = 2.0 * p) {
        sum += weight * gradientNoise(p, seed + std::uint64_t(o));
        weights += weight;
    }
    return sum / weights;
}

/// A uniform double in [0, 1) from a counter.
inline double uniform(std::uint64_t seed, std::uint64_t n) { return double(mix(seed ^ mix(n)) >> 11) * 0x1.0p-53; }

}  // namespace spbpm::noise
