// A reusable chi-square goodness-of-fit test for sampling routines, in the manner of
// Mitsuba's ChiSquareTest and pbrt's chi2 tests: samples are binned on a 2D domain (a
// rectangle, or the sphere of directions in (cos theta, phi)), the pdf is integrated
// over every bin by stratified sub-sampling, bins with an expected count below 5 are
// pooled, and the Pearson statistic's p-value comes from the regularized incomplete
// gamma function.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <vector>
#include "core/frame.h"
#include "core/random.h"
#include "core/vector.h"

/// Requires a chi-square test to accept at the file's level kAlpha (its own
/// Sidak-corrected level); Catch's INFO reports the test's summary on failure.
#define REQUIRE_CHI2(result)               \
    do {                                   \
        const chi2::Result& r_ = (result); \
        INFO(r_.summary);                  \
        REQUIRE(r_.pValue > kAlpha);       \
    } while (0)

namespace spbpm::chi2 {

/// Q(a, x) = Gamma(a, x) / Gamma(a), the upper regularized incomplete gamma function
/// (series for x < a + 1, Lentz's continued fraction otherwise; Numerical Recipes 6.2).
inline double regularizedGammaQ(double a, double x) {
    if (!(x > 0)) return 1;
    double logPrefactor = -x + a * std::log(x) - std::lgamma(a);
    if (x < a + 1) {
        double ap = a, term = 1 / a, sum = term;
        for (int n = 0; n < 100000; ++n) {
            ap += 1;
            term *= x / ap;
            sum += term;
            if (std::abs(term) < std::abs(sum) * 1e-16) break;
        }
        return std::max(0.0, 1 - sum * std::exp(logPrefactor));
    }
    constexpr double tiny = 1e-300;
    double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
    for (int i = 1; i < 100000; ++i) {
        double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1 / d;
        double delta = d * c;
        h *= delta;
        if (std::abs(delta - 1) < 1e-16) break;
    }
    return std::exp(logPrefactor) * h;
}

/// The probability that a chi-square variable with dof degrees of freedom exceeds stat.
inline double pValue(double statistic, double dof) { return regularizedGammaQ(dof / 2, statistic / 2); }

/// The per-test significance that keeps the chance of any false rejection among
/// `tests` independent tests at `alpha` (Sidak correction).
inline double sidakAlpha(double alpha, int tests) { return 1 - std::pow(1 - alpha, 1.0 / tests); }

struct Result {
    double statistic = 0;
    int dof = 0;
    double pValue = 0;
    std::string summary;  // for INFO: the numbers and the worst cells
};

/// Pearson's test of observed against expected counts. Cells below minExpected are
/// pooled (smallest first) into one cell; a cell expecting nothing that received
/// samples fails the test outright.
inline Result pearson(const std::vector<double>& observed, const std::vector<double>& expected,
                      double minExpected = 5) {
    Result r;
    std::ostringstream out;
    std::vector<size_t> order(observed.size());
    std::iota(order.begin(), order.end(), size_t(0));
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return expected[a] < expected[b]; });
    double pooledObserved = 0, pooledExpected = 0;
    std::vector<std::pair<double, size_t>> contributions;
    for (size_t i : order) {
        double o = observed[i], e = expected[i];
        if (e <= 0) {
            if (o > 0) {
                out << "cell " << i << " expected 0 samples but received " << o;
                r.statistic = INFINITY;
                r.pValue = 0;
                r.summary = out.str();
                return r;
            }
            continue;
        }
        if (e < minExpected || (pooledExpected > 0 && pooledExpected < minExpected)) {
            pooledObserved += o;
            pooledExpected += e;
            continue;
        }
        double c = (o - e) * (o - e) / e;
        contributions.push_back({c, i});
        r.statistic += c;
        ++r.dof;
    }
    if (pooledExpected > 0) {
        r.statistic += (pooledObserved - pooledExpected) * (pooledObserved - pooledExpected) / pooledExpected;
        ++r.dof;
    }
    r.dof -= 1;  // the total is fixed
    r.pValue = r.dof > 0 ? pValue(r.statistic, r.dof) : 1;
    out << "chi2 = " << r.statistic << ", dof = " << r.dof << ", p = " << r.pValue
        << "; pooled: observed " << pooledObserved << " expected " << pooledExpected << "; worst cells:";
    std::sort(contributions.rbegin(), contributions.rend());
    for (size_t k = 0; k < std::min<size_t>(5, contributions.size()); ++k) {
        size_t i = contributions[k].second;
        out << " [" << i << ": observed " << observed[i] << " expected " << expected[i] << "]";
    }
    r.summary = out.str();
    return r;
}

struct Point2 {
    double x = 0, y = 0;
};

/// A rectangle [x0, x1) x [y0, y1) cut into nx x ny bins.
struct Grid {
    double x0, x1, y0, y1;
    int nx, ny;
    int cellCount() const { return nx * ny; }
    /// The bin of (x, y), or -1 outside.
    int cell(double x, double y) const {
        // a sample a rounding error outside the edges still counts in the edge bin
        double ex = 1e-6 * (x1 - x0), ey = 1e-6 * (y1 - y0);
        if (!(x >= x0 - ex && x <= x1 + ex && y >= y0 - ey && y <= y1 + ey)) return -1;
        int i = std::clamp(int((x - x0) / (x1 - x0) * nx), 0, nx - 1);
        int j = std::clamp(int((y - y0) / (y1 - y0) * ny), 0, ny - 1);
        return j * nx + i;
    }
};

struct CellIntegral {
    double mass = 0;
    bool edge = false;  // the pdf was zero at some strata and not at others
};

/// The integral of pdf over bin (i, j), by one jittered point in each of sub x sub
/// strata (unbiased, and accurate to about 0.3 sub^-1.5 of the bin's mass where the
/// support's edge crosses it).
template <typename Pdf>
CellIntegral integrateCell(const Grid& g, int i, int j, Pdf& pdf, int sub, Rng& rng) {
    double dx = (g.x1 - g.x0) / g.nx, dy = (g.y1 - g.y0) / g.ny;
    double sum = 0;
    int zeros = 0;
    for (int a = 0; a < sub; ++a)
        for (int b = 0; b < sub; ++b) {
            double x = g.x0 + dx * (i + (a + rng.uniform()) / sub);
            double y = g.y0 + dy * (j + (b + rng.uniform()) / sub);
            double v = pdf(x, y);
            if (std::isfinite(v) && v > 0) sum += v;
            else ++zeros;
        }
    return {sum * dx * dy / (sub * sub), zeros > 0 && zeros < sub * sub};
}

/// The test on a rectangle: sample(Rng&) returns an optional Point2 (empty when the
/// routine declines to sample), pdf(x, y) its density in dx dy. Samples that are empty
/// or fall outside the grid share one extra cell, which expects n (1 - integral of the
/// pdf over the grid); a non-finite sample goes to a cell that expects none.
template <typename Sample, typename Pdf>
Result test2D(const Grid& grid, size_t n, Sample&& sample, Pdf&& pdf, uint64_t seed = 1, int sub = 32) {
    std::vector<double> observed(grid.cellCount() + 2, 0.0), expected(grid.cellCount() + 2, 0.0);
    const size_t residual = grid.cellCount(), invalid = grid.cellCount() + 1;
    Rng rng(seed, 7);
    for (size_t k = 0; k < n; ++k) {
        std::optional<Point2> p = sample(rng);
        if (!p) { observed[residual] += 1; continue; }
        if (!std::isfinite(p->x) || !std::isfinite(p->y)) { observed[invalid] += 1; continue; }
        int c = grid.cell(p->x, p->y);
        observed[c < 0 ? residual : size_t(c)] += 1;
    }
    Rng integrationRng(seed, 8);
    double total = 0;
    int refinements = 0;
    for (int j = 0; j < grid.ny; ++j)
        for (int i = 0; i < grid.nx; ++i) {
            CellIntegral cell = integrateCell(grid, i, j, pdf, sub, integrationRng);
            size_t c = size_t(j * grid.nx + i);
            // Where the support's edge crosses the bin, integrate more finely: the
            // outside cell's expectation is 1 minus the sum of all, so the errors of
            // all edge bins add up there. A thin sliver of support can also escape
            // the strata: look closer before declaring that samples landed where
            // the pdf is zero.
            if (cell.edge || (cell.mass == 0 && observed[c] > 0 && refinements++ < 64))
                cell = integrateCell(grid, i, j, pdf, 6 * sub, integrationRng);
            expected[c] = cell.mass * double(n);
            total += cell.mass;
        }
    // A routine may decline on a boundary of measure zero (a rounding case): an
    // outside cell expecting nothing then takes part in the pooling instead of
    // failing on one sample. Declining on a set of any real size still fails.
    expected[residual] = std::max(1e-3, (1 - total) * double(n));
    Result r = pearson(observed, expected);
    std::ostringstream out;
    out << r.summary << "; outside/declined: observed " << observed[residual] << " expected "
        << expected[residual] << "; non-finite: " << observed[invalid];
    r.summary = out.str();
    return r;
}

/// The test on the sphere of directions, binned in (z, phi) of `frame` for z in
/// [zMin, 1] (dOmega = dz dphi, so the pdf needs no Jacobian): sample(Rng&) returns an
/// optional unit Vec3, pdf(Vec3) its solid-angle density. Directions below zMin count
/// in the outside cell; a direction that is not of unit length counts as non-finite.
template <typename Sample, typename Pdf>
Result testDirections(size_t n, const Frame& frame, double zMin, Sample&& sample, Pdf&& pdf,
                      uint64_t seed = 1, int nz = 20, int nphi = 40, int sub = 32) {
    constexpr double twoPi = 6.283185307179586;
    Grid grid{zMin, 1.0, 0.0, twoPi, nz, nphi};
    auto sample2 = [&](Rng& rng) -> std::optional<Point2> {
        std::optional<Vec3> w = sample(rng);
        if (!w) return std::nullopt;
        if (!(std::abs(length(*w) - 1) < 1e-4f)) return Point2{NAN, NAN};
        Vec3 l = frame.toLocal(*w);
        double phi = std::atan2(double(l.y), double(l.x));
        if (phi < 0) phi += twoPi;
        return Point2{std::clamp(double(l.z), -1.0, 1.0), phi};
    };
    auto pdf2 = [&](double z, double phi) {
        double r = std::sqrt(std::max(0.0, 1 - z * z));
        Vec3 l(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
        return double(pdf(frame.toWorld(l)));
    };
    return test2D(grid, n, sample2, pdf2, seed, sub);
}

}  // namespace spbpm::chi2
