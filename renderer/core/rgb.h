// Linear RGB with Rec.709 primaries: the renderer's only spectral representation.
#pragma once
#include <cmath>

namespace spbpm {

struct Rgb {
    float r = 0, g = 0, b = 0;

    constexpr Rgb() = default;
    constexpr Rgb(float r_, float g_, float b_) : r(r_), g(g_), b(b_) {}
    constexpr explicit Rgb(float v) : r(v), g(v), b(v) {}

    constexpr float operator[](int i) const { return i == 0 ? r : (i == 1 ? g : b); }
    constexpr Rgb operator+(Rgb o) const { return {r + o.r, g + o.g, b + o.b}; }
    constexpr Rgb operator-(Rgb o) const { return {r - o.r, g - o.g, b - o.b}; }
    constexpr Rgb operator*(Rgb o) const { return {r * o.r, g * o.g, b * o.b}; }
    constexpr Rgb operator*(float s) const { return {r * s, g * s, b * s}; }
    constexpr Rgb operator/(float s) const { return {r / s, g / s, b / s}; }
    Rgb& operator+=(Rgb o) { r += o.r; g += o.g; b += o.b; return *this; }
    Rgb& operator*=(Rgb o) { r *= o.r; g *= o.g; b *= o.b; return *this; }
    Rgb& operator*=(float s) { r *= s; g *= s; b *= s; return *this; }

    constexpr bool isBlack() const { return r == 0 && g == 0 && b == 0; }
    constexpr float maxValue() const { return r > g ? (r > b ? r : b) : (g > b ? g : b); }
    constexpr float average() const { return (r + g + b) / 3.0f; }
    bool isFinite() const { return std::isfinite(r) && std::isfinite(g) && std::isfinite(b); }
};

constexpr Rgb operator*(float s, Rgb c) { return c * s; }

/// Rec.709 luminance, the quantity the accuracy metric is defined on.
constexpr double luminance(double r, double g, double b) { return 0.2126 * r + 0.7152 * g + 0.0722 * b; }
constexpr float luminance(Rgb c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

/// An RGB sum kept in double, for accumulation over many samples.
struct RgbSum {
    double r = 0, g = 0, b = 0;
    void add(Rgb c) { r += c.r; g += c.g; b += c.b; }
    void add(const RgbSum& o) { r += o.r; g += o.g; b += o.b; }
    Rgb scaled(double s) const { return {float(r * s), float(g * s), float(b * s)}; }
};

}  // namespace spbpm
