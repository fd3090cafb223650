// The stratified pairs of a camera path (core/stratified_sequence.h): every
// aligned block of 2^m points of a pair is a (0,m,2)-net, each point alone is
// uniform, pairs and sequences are independent of one another, and the QMC
// gain is there; the generator goes on with its own PCG stream after them.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>
#include "chi_square.h"
#include "core/random.h"
#include "integrators/common/integrator.h"

using namespace spbpm;

namespace {

constexpr int kSequences = StratifiedSequence::kSequences;

/// Pair `pair` of point n of sequence s of a pixel (global iteration n K + s).
Vec2 pointOf(uint64_t seed, uint64_t pixel, int s, int64_t n, int pair) {
    StratifiedSequence q(seed, n * kSequences + s, pixel);
    for (int k = 0; k < pair; ++k) q.next2D();
    return q.next2D();
}

/// Whether the points put exactly one point in every cell of each 2^a x 2^b grid, a + b = m.
bool isNet(const std::vector<Vec2>& points, int m) {
    for (int a = 0; a <= m; ++a) {
        const int nx = 1 << a, ny = 1 << (m - a);
        std::vector<int> cells(size_t(nx) * ny, 0);
        for (Vec2 p : points) ++cells[size_t(int(p.y * float(ny))) * nx + size_t(int(p.x * float(nx)))];
        for (int c : cells)
            if (c != 1) return false;
    }
    return true;
}

/// Pearson's test that (u, v) pairs are uniform on a 16 x 16 grid.
chi2::Result uniformity(const std::vector<Vec2>& uv) {
    constexpr int kCells = 16;
    std::vector<double> observed(kCells * kCells, 0), expected(kCells * kCells, double(uv.size()) / (kCells * kCells));
    for (Vec2 p : uv) observed[size_t(int(p.y * kCells)) * kCells + size_t(int(p.x * kCells))] += 1;
    return chi2::pearson(observed, expected);
}

}  // namespace

TEST_CASE("The second Sobol dimension is the classic one", "[stratified]") {
    const float expected[8] = {0, 0.5f, 0.75f, 0.25f, 0.625f, 0.125f, 0.375f, 0.875f};
    for (uint32_t i = 0; i < 8; ++i) CHECK(float(StratifiedSequence::sobolSecond(i)) * 0x1p-32f == expected[i]);
    CHECK(StratifiedSequence::reverseBits(1) == 0x80000000u);
    CHECK(StratifiedSequence::reverseBits(0x12345678u) == 0x1E6A2C48u);
}

TEST_CASE("Every aligned block of 2^m points of a pair is a (0,m,2)-net", "[stratified]") {
    for (uint64_t pixel : {0u, 17u, 65535u})
        for (int s : {0, 5})
            for (int pair : {0, 1, StratifiedSequence::kPairs - 1})
                for (int m = 0; m <= 10; ++m)
                    for (int64_t block : {0, 1, 3}) {
                        std::vector<Vec2> points;
                        for (int64_t n = block << m; n < (block + 1) << m; ++n) points.push_back(pointOf(7, pixel, s, n, pair));
                        INFO("pixel " << pixel << " sequence " << s << " pair " << pair << " m " << m << " block " << block);
                        REQUIRE(isNet(points, m));
                    }
}

TEST_CASE("Within its stratum each point of a block lies at its own place: both coordinates are scrambled", "[stratified]") {
    // An aligned block of 2^m Sobol points, shuffled but not scrambled, shares
    // every digit beyond the m-th: each point would sit at the same offset within
    // its 1/2^m stratum. Owen scrambling draws those digits afresh per point.
    constexpr int m = 6, n = 1 << m;
    for (int pair : {0, 3}) {
        std::vector<double> dx, dy;
        for (int64_t i = 0; i < n; ++i) {
            const Vec2 p = pointOf(13, 99, 4, i, pair);
            dx.push_back(double(p.x) * n - std::floor(double(p.x) * n));
            dy.push_back(double(p.y) * n - std::floor(double(p.y) * n));
        }
        for (const auto* offsets : {&dx, &dy}) {
            double mean = 0, var = 0;
            for (double d : *offsets) mean += d / n;
            for (double d : *offsets) var += (d - mean) * (d - mean) / (n - 1);
            INFO("pair " << pair << ": offsets' mean " << mean << ", variance " << var << " (uniform: 1/12)");
            CHECK(var > 0.5 / 12);
            CHECK(var < 1.5 / 12);
        }
    }
}

TEST_CASE("A stratified render's camera paths take the pairs: a pixel's film positions over one sequence form nets", "[stratified]") {
    TraceSettings trace;
    constexpr int m = 8;
    for (PathSampler sampler : {PathSampler::Stratified, PathSampler::Independent}) {
        trace.sampler = sampler;
        std::vector<Vec2> positions;
        for (int64_t n = 0; n < (1 << m); ++n) positions.push_back(cameraPathRng(trace, n * kSequences + 3, 321).uniform2D());
        INFO(kPathSamplerNames.name(sampler));
        CHECK(isNet(positions, m) == (sampler == PathSampler::Stratified));
    }
}

TEST_CASE("Each stratified point alone is uniform, and pairs and sequences are independent", "[stratified]") {
    // Over many pixels (independent randomizations), at a fixed index.
    const int tests = 5;
    const double alpha = chi2::sidakAlpha(0.01, tests);
    constexpr int kPixels = 40000;
    std::vector<Vec2> first, second, crossPairs, crossSequences, oneD;
    for (uint64_t p = 0; p < kPixels; ++p) {
        first.push_back(pointOf(3, p, 2, 37, 0));
        second.push_back(pointOf(3, p, 2, 37, 4));
        crossPairs.push_back({pointOf(3, p, 2, 37, 0).x, pointOf(3, p, 2, 37, 1).x});
        crossSequences.push_back({pointOf(3, p, 2, 37, 0).x, pointOf(3, p, 3, 37, 0).x});
        StratifiedSequence q(3, 37 * kSequences + 2, p);
        const float u = q.next1D();
        oneD.push_back({u, q.next1D()});
    }
    for (const auto* set : {&first, &second, &crossPairs, &crossSequences, &oneD}) {
        const chi2::Result r = uniformity(*set);
        INFO(r.summary);
        CHECK(r.pValue > alpha);
    }
}

TEST_CASE("Two pairs of one pixel are not one net seen twice", "[stratified]") {
    // Without the shuffle, pair k's point n and pair j's point n would share
    // their first digits: (x_k, x_j) over a block would fill only 2 of 4 quadrants,
    // 4 of 16 cells... With it, 256 points of (x_0, x_1) spread over a 4 x 4 grid as
    // independent points would.
    std::vector<double> observed(16, 0), expected(16, 0);
    for (uint64_t pixel = 0; pixel < 200; ++pixel)
        for (int64_t n = 0; n < 256; ++n) {
            const float a = pointOf(11, pixel, 0, n, 0).x, b = pointOf(11, pixel, 0, n, 1).x;
            observed[size_t(int(a * 4)) * 4 + size_t(int(b * 4))] += 1;
        }
    for (double& e : expected) e = 200.0 * 256 / 16;
    const chi2::Result r = chi2::pearson(observed, expected);
    INFO(r.summary);
    CHECK(r.pValue > 0.001);
}

TEST_CASE("Stratified pairs integrate a smooth function with far less variance than independent numbers", "[stratified]") {
    // f = x y over 64 points: the mean over randomizations is 1/4 (unbiased), and
    // its variance is far below the independent estimate's Var(f) / 64 = (7/144) / 64.
    constexpr int kRuns = 4000, kPoints = 64;
    double sum = 0, sum2 = 0;
    for (uint64_t pixel = 0; pixel < kRuns; ++pixel) {
        double mean = 0;
        for (int64_t n = 0; n < kPoints; ++n) {
            const Vec2 p = pointOf(5, pixel, 1, n, 2);
            mean += double(p.x) * p.y / kPoints;
        }
        sum += mean;
        sum2 += mean * mean;
    }
    const double mean = sum / kRuns, variance = sum2 / kRuns - mean * mean;
    const double independent = (1.0 / 9 - 1.0 / 16) / kPoints;
    INFO("mean " << mean << " variance " << variance << " against " << independent);
    CHECK(std::abs(mean - 0.25) < 4 * std::sqrt(variance / kRuns));
    CHECK(std::sqrt(variance / kRuns) < 1e-4);  // the test sees a bias of 4e-4
    CHECK(variance < independent / 20);
}

TEST_CASE("A stratified generator hands out its pairs, then its own PCG stream", "[stratified]") {
    Rng plain(42, 9), stratified(42, 9);
    stratified.stratify(StratifiedSequence(1, 12, 9));
    StratifiedSequence same(1, 12, 9);
    const Vec2 a = stratified.uniform2D(), b = same.next2D();
    CHECK(a.x == b.x);
    CHECK(a.y == b.y);
    CHECK(stratified.uniform() == same.next1D());
    for (int k = 2; k < StratifiedSequence::kPairs; ++k) stratified.uniform2D();
    for (int k = 0; k < 100; ++k) REQUIRE(stratified.uniform() == plain.uniform());
}
