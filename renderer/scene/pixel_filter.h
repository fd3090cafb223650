// The film's reconstruction filter (Mitsuba's `rfilter`), applied by importance
// sampling. A camera sample of pixel (px, py) lands at the pixel's centre plus
// an offset (dx, dy) drawn from the separable filter f(dx) f(dy), cut to the film,
// and carries the weight w = f(dx) f(dy) / (M q(dx, dy)), where q is the density
// drawn from and M the filter's mass on the film. Then
//     E[w L] = integral of f L / integral of f, both over the film,
// the value Mitsuba's splatting film converges to, border pixels included.
// q is piecewise constant on bins of 1/64 pixel holding f's exact mass (in closed
// form), so w is f over its bin's mean (1 for the box, within a few per cent elsewhere).
#pragma once
#include <vector>
#include "core/enum_names.h"
#include "core/vector.h"

namespace spbpm {

class SceneNode;

class PixelFilter {
public:
    enum class Type { Box, Tent, Gaussian };

    /// The box of radius 1/2: uniform within the pixel, weight 1.
    PixelFilter() = default;
    PixelFilter(Type type, double radius, double stddev = 0);
    static PixelFilter create(const SceneNode& node);

    Type type() const { return type_; }
    double radius() const { return radius_; }
    /// f along one axis, at offset x from the pixel's centre (in pixels).
    double eval(double x) const;
    /// The integral of f over [a, b], in closed form.
    double integral(double a, double b) const;

    /// Builds the sampling tables for a film of this size; call before sample().
    void prepare(int width, int height);

    struct Sample {
        float x, y;  // film position in pixels, (0, 0) the top-left corner
        float weight;
    };
    Sample sample(int px, int py, Vec2 u) const;
    /// The density, in film area, with which sample() places a sample of pixel (px, py) at (x, y).
    double pdf(int px, int py, double x, double y) const;

private:
    /// One axis of the film: by pixel, the bins [first, end) its filter keeps on the film.
    struct Axis {
        std::vector<int> first, end;
    };
    void sampleAxis(const Axis& axis, int pixel, float u, float& x, float& weight) const;
    double pdfAxis(const Axis& axis, int pixel, double x) const;

    Type type_ = Type::Box;
    double radius_ = 0.5, stddev_ = 0;
    double reach_ = 0.5;                 // the table's half-width: radius up to a multiple of 1/2
    std::vector<double> cumulative_;     // mass of f on [-reach, edge of bin i]; size bins + 1
    std::vector<double> binMass_;
    Axis x_, y_;
};

inline constexpr EnumNames<PixelFilter::Type, 3> kPixelFilterNames{
    {{{PixelFilter::Type::Box, "box"}, {PixelFilter::Type::Tent, "tent"}, {PixelFilter::Type::Gaussian, "gaussian"}}}};

}  // namespace spbpm
