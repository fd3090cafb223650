// Every sampling routine against its pdf: the warps, Distribution1D, the BSDFs and the
// lights, by chi-square (tests/chi_square.h) and by the identities each must keep.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "chi_square.h"
#include "core/distribution.h"
#include "core/frame.h"
#include "core/random.h"
#include "core/warp.h"
#include "geometry/shape.h"
#include "geometry/surface_hit.h"
#include "lights/area_light.h"
#include "lights/environment_map.h"
#include "lights/infinite_lights.h"
#include "lights/light_sampler.h"
#include "lights/point_lights.h"
#include "materials/conductor.h"
#include "materials/dielectric.h"
#include "materials/diffuse.h"
#include "materials/fresnel.h"
#include "materials/thin_dielectric.h"
#include "scene/pixel_filter.h"
#include "scene/scene.h"

using namespace spbpm;
using chi2::Point2;

namespace {

constexpr size_t kSamples = 1000000;
constexpr double kPiD = 3.14159265358979323846;
// The number of chi-square tests in this file that must accept (keep it current):
// each runs at the Sidak-corrected level, so that all together reject a correct
// sampler with probability 0.01.
constexpr int kChi2Tests = 40;
const double kAlpha = chi2::sidakAlpha(0.01, kChi2Tests);

Vec2 u2(Rng& rng) {
    float a = rng.uniform();
    return {a, rng.uniform()};
}

bool near(double a, double b, double rel, double abs = 0) {
    return std::abs(a - b) <= std::max(abs, rel * std::max(std::abs(a), std::abs(b)));
}
bool near(Vec3 a, Vec3 b, float tol) { return length(a - b) <= tol; }
bool near(Rgb a, Rgb b, double rel, double abs = 1e-7) {
    return near(a.r, b.r, rel, abs) && near(a.g, b.g, rel, abs) && near(a.b, b.b, rel, abs);
}

SurfaceHit makeHit(Vec3 p, Vec3 ng, Vec3 ns) {
    SurfaceHit h;
    h.p = p;
    h.ng = normalize(ng);
    h.ns = normalize(ns);
    h.offsetScale = 1e-4f;
    return h;
}

Vec3 fromSpherical(double cosTheta, double phi) {
    double s = std::sqrt(std::max(0.0, 1 - cosTheta * cosTheta));
    return Vec3(float(s * std::cos(phi)), float(s * std::sin(phi)), float(cosTheta));
}

// --- shapes for the area lights -------------------------------------------------

/// The parallelogram origin + s eu + t ev, (s, t) in [0,1]^2, as three triangles of
/// unequal area (1/2, 3/8, 1/8) so that the choice of triangle is exercised; its front
/// is cross(eu, ev).
Shape makeParallelogram(Vec3 origin, Vec3 eu, Vec3 ev, Rgb emission, bool twoSided) {
    Shape s;
    s.name = "parallelogram";
    TriangleMesh m;
    auto at = [&](float a, float b) { return origin + eu * a + ev * b; };
    m.positions = {at(0, 0), at(1, 0), at(1, 1), at(0, 1), at(0.25f, 1)};
    m.indices = {0, 1, 2, 0, 2, 4, 0, 4, 3};
    s.geometry = m;
    s.emission = emission;
    s.twoSided = twoSided;
    s.prepareSampling();
    return s;
}

Shape makeSphere(Vec3 center, float radius, Rgb emission) {
    Shape s;
    s.name = "sphere";
    s.geometry = Sphere{center, radius};
    s.emission = emission;
    s.prepareSampling();
    return s;
}

/// The first intersection of the ray o + t w (t > 0) with the shape, computed
/// independently of the renderer in double: the point and the front normal.
std::optional<SurfaceHit> intersect(const Shape& shape, Vec3 o, Vec3 w) {
    double best = INFINITY;
    Vec3 bestN;
    if (const auto* sp = std::get_if<Sphere>(&shape.geometry)) {
        double oc[3] = {double(o.x) - sp->center.x, double(o.y) - sp->center.y, double(o.z) - sp->center.z};
        double b = oc[0] * w.x + oc[1] * w.y + oc[2] * w.z;
        double c = oc[0] * oc[0] + oc[1] * oc[1] + oc[2] * oc[2] - double(sp->radius) * sp->radius;
        double disc = b * b - c;
        if (disc < 0) return std::nullopt;
        double t0 = -b - std::sqrt(disc), t1 = -b + std::sqrt(disc);
        best = t0 > 0 ? t0 : (t1 > 0 ? t1 : INFINITY);
        if (!std::isfinite(best)) return std::nullopt;
        bestN = normalize(o + w * float(best) - sp->center);
    } else {
        const auto& m = std::get<TriangleMesh>(shape.geometry);
        for (size_t i = 0; i < m.triangleCount(); ++i) {
            Vec3 a = m.positions[m.indices[3 * i]], b = m.positions[m.indices[3 * i + 1]],
                 c = m.positions[m.indices[3 * i + 2]];
            // Moller-Trumbore in double
            double e1[3] = {b.x - a.x, b.y - a.y, b.z - a.z}, e2[3] = {c.x - a.x, c.y - a.y, c.z - a.z};
            double d[3] = {w.x, w.y, w.z}, s[3] = {o.x - a.x, o.y - a.y, o.z - a.z};
            auto crs = [](const double* u, const double* v, double* r) {
                r[0] = u[1] * v[2] - u[2] * v[1];
                r[1] = u[2] * v[0] - u[0] * v[2];
                r[2] = u[0] * v[1] - u[1] * v[0];
            };
            auto dt = [](const double* u, const double* v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; };
            double p[3], q[3];
            crs(d, e2, p);
            double det = dt(e1, p);
            if (std::abs(det) < 1e-14) continue;
            double bu = dt(s, p) / det;
            crs(s, e1, q);
            double bv = dt(d, q) / det;
            double t = dt(e2, q) / det;
            if (bu < 0 || bv < 0 || bu + bv > 1 || !(t > 0) || t >= best) continue;
            best = t;
            bestN = normalize(cross(b - a, c - a));
        }
        if (!std::isfinite(best)) return std::nullopt;
    }
    SurfaceHit h;
    h.t = float(best);
    h.p = o + w * float(best);
    h.ng = h.ns = bestN;
    h.shape = &shape;
    return h;
}

/// The density of directions from ref that sampleLi should produce: the solid-angle
/// form of 1/area at the first visible point, when that point emits towards ref.
double expectedLiPdf(const Shape& shape, const AreaLight& light, Vec3 ref, Vec3 w) {
    auto h = intersect(shape, ref, w);
    if (!h) return 0;
    double cosLight = dot(h->ng, w);
    if (!(shape.twoSided ? cosLight != 0 : cosLight < 0)) return 0;
    double d2 = double(h->t) * h->t;
    double pdf = d2 / (std::abs(cosLight) * shape.area());
    (void)light;
    return pdf;
}

/// A frame looking from ref at the centre of the shape, and the cosine of a cone
/// (with some margin) that holds the shape as seen from ref.
std::pair<Frame, double> viewCone(const Shape& shape, Vec3 ref) {
    Bounds3 b = shape.bounds();
    Vec3 axis = normalize(b.center() - ref);
    double zMin = 1;
    if (const auto* sp = std::get_if<Sphere>(&shape.geometry)) {
        double d = length(sp->center - ref);
        zMin = std::sqrt(1 - (sp->radius / d) * (sp->radius / d));
    } else {
        for (Vec3 p : std::get<TriangleMesh>(shape.geometry).positions)
            zMin = std::min(zMin, double(dot(axis, normalize(p - ref))));
    }
    return {Frame(axis), std::max(-1.0, zMin - 0.05 * (1 - zMin) - 1e-3)};
}

}  // namespace

// =================================================================================
// The chi-square helper itself
// =================================================================================

TEST_CASE("sampling: chi2: the incomplete gamma function gives known chi-square p-values", "[sampling][chi2]") {
    // dof 2: p = exp(-x/2)
    for (double x : {0.1, 1.0, 5.0, 20.0}) CHECK(near(chi2::pValue(x, 2), std::exp(-x / 2), 1e-10));
    // tabulated critical values
    CHECK(near(chi2::pValue(3.841458820694124, 1), 0.05, 1e-6));
    CHECK(near(chi2::pValue(18.307038053275146, 10), 0.05, 1e-6));
    CHECK(near(chi2::pValue(23.209251158954356, 10), 0.01, 1e-6));
    CHECK(near(chi2::pValue(124.34211340400407, 100), 0.05, 1e-6));
    // large dof, both branches of the evaluation, against the Wilson-Hilferty
    // normal approximation (good to about 1% here)
    auto wilsonHilferty = [](double x, double k) {
        double z = (std::cbrt(x / k) - (1 - 2 / (9 * k))) / std::sqrt(2 / (9 * k));
        return 0.5 * std::erfc(z / std::sqrt(2.0));
    };
    for (double x : {700.0, 799.0, 900.0, 1000.0}) {
        INFO("x = " << x);
        CHECK(near(chi2::pValue(x, 799), wilsonHilferty(x, 799), 0.03));
    }
    CHECK(near(chi2::sidakAlpha(0.01, 1), 0.01, 1e-12));
}

TEST_CASE("sampling: chi2: the helper accepts a correct pdf and rejects wrong ones", "[sampling][chi2]") {
    auto uniformHemisphere = [](Rng& rng) -> std::optional<Vec3> { return sampleUniformCone(u2(rng), 0); };
    SECTION("uniform hemisphere samples against the uniform pdf are accepted") {
        REQUIRE_CHI2(chi2::testDirections(kSamples, Frame(Vec3(0, 0, 1)), -1, uniformHemisphere,
                                          [](Vec3 w) { return w.z > 0 ? 1 / (2 * kPiD) : 0; }));
    }
    SECTION("uniform hemisphere samples against the cosine pdf are rejected") {
        auto r = chi2::testDirections(kSamples, Frame(Vec3(0, 0, 1)), -1, uniformHemisphere,
                                      [](Vec3 w) { return cosineHemispherePdf(w.z); });
        INFO(r.summary);
        CHECK(r.pValue < 1e-12);
    }
    SECTION("a subtly wrong pdf (cos^1.05 lobe for cosine samples) is rejected") {
        auto r = chi2::testDirections(
            kSamples, Frame(Vec3(0, 0, 1)), -1,
            [](Rng& rng) -> std::optional<Vec3> { return sampleCosineHemisphere(u2(rng)); },
            [](Vec3 w) { return w.z > 0 ? (2.05 / (2 * kPiD)) * std::pow(double(w.z), 1.05) : 0.0; });
        INFO(r.summary);
        CHECK(r.pValue < 1e-6);
    }
    SECTION("samples where the pdf is zero fail outright") {
        auto r = chi2::testDirections(
            kSamples / 10, Frame(Vec3(0, 0, 1)), -1,
            [](Rng& rng) -> std::optional<Vec3> { return sampleUniformSphere(u2(rng)); },
            [](Vec3 w) { return w.z > 0 ? 1 / (2 * kPiD) : 0; });
        CHECK(r.pValue == 0);
    }
    SECTION("a sampler that declines more often than its pdf says is rejected") {
        auto r = chi2::testDirections(
            kSamples, Frame(Vec3(0, 0, 1)), -1,
            [](Rng& rng) -> std::optional<Vec3> {
                Vec3 w = sampleUniformSphere(u2(rng));
                if (w.z < 0 && rng.uniform() < 0.01f) return std::nullopt;
                return w;
            },
            [](Vec3) { return uniformSpherePdf(); });
        INFO(r.summary);
        CHECK(r.pValue < 1e-6);
    }
}

// =================================================================================
// Warps
// =================================================================================

TEST_CASE("sampling: warp: uniform disk has area density 1/pi", "[sampling][warp]") {
    size_t outside = 0;
    auto r = chi2::test2D(
        chi2::Grid{-1, 1, -1, 1, 30, 30}, kSamples,
        [&](Rng& rng) -> std::optional<Point2> {
            Vec2 d = sampleUniformDisk(u2(rng));
            if (d.x * d.x + d.y * d.y > 1 + 1e-6f) ++outside;
            return Point2{d.x, d.y};
        },
        [](double x, double y) { return x * x + y * y < 1 ? 1 / kPiD : 0; });
    REQUIRE_CHI2(r);
    CHECK(outside == 0);
    CHECK(sampleUniformDisk({0.5f, 0.5f}).x == 0);
}

TEST_CASE("sampling: warp: cosine hemisphere matches cosineHemispherePdf", "[sampling][warp]") {
    REQUIRE_CHI2(chi2::testDirections(
        kSamples, Frame(Vec3(0, 0, 1)), -1,
        [](Rng& rng) -> std::optional<Vec3> { return sampleCosineHemisphere(u2(rng)); },
        [](Vec3 w) { return cosineHemispherePdf(w.z); }));
    CHECK(cosineHemispherePdf(-0.5f) == 0);
    CHECK(near(cosineHemispherePdf(1), 1 / kPiD, 1e-6));
}

TEST_CASE("sampling: warp: uniform sphere matches uniformSpherePdf", "[sampling][warp]") {
    REQUIRE_CHI2(chi2::testDirections(
        kSamples, Frame(normalize(Vec3(0.3f, -0.5f, 0.8f))), -1,
        [](Rng& rng) -> std::optional<Vec3> { return sampleUniformSphere(u2(rng)); },
        [](Vec3) { return uniformSpherePdf(); }));
    CHECK(near(uniformSpherePdf(), 1 / (4 * kPiD), 1e-6));
}

TEST_CASE("sampling: warp: uniform cone matches uniformConePdf", "[sampling][warp]") {
    for (float cosMax : {0.995f, 0.8f, 0.2f, -0.6f}) {
        INFO("cosThetaMax = " << cosMax);
        double zMin = std::max(-1.0, cosMax - 0.05 * (1 - cosMax));
        REQUIRE_CHI2(chi2::testDirections(
            kSamples, Frame(Vec3(0, 0, 1)), zMin,
            [&](Rng& rng) -> std::optional<Vec3> { return sampleUniformCone(u2(rng), cosMax); },
            [&](Vec3 w) { return w.z >= cosMax ? uniformConePdf(cosMax) : 0.0f; }));
        CHECK(near(uniformConePdf(cosMax), 1 / (2 * kPiD * (1 - double(cosMax))), 1e-4));
    }
}

TEST_CASE("sampling: warp: uniform triangle gives barycentrics uniform in area", "[sampling][warp]") {
    size_t invalid = 0;
    auto r = chi2::test2D(
        chi2::Grid{0, 1, 0, 1, 25, 25}, kSamples,
        [&](Rng& rng) -> std::optional<Point2> {
            Vec2 b = sampleUniformTriangle(u2(rng));
            if (b.x < 0 || b.y < 0 || b.x + b.y > 1 + 1e-6f) ++invalid;
            return Point2{b.x, b.y};
        },
        [](double b0, double b1) { return b0 + b1 <= 1 ? 2.0 : 0.0; });
    REQUIRE_CHI2(r);
    CHECK(invalid == 0);
}

TEST_CASE("sampling: warp: the orthonormal frame is orthonormal and right-handed", "[sampling][warp]") {
    Rng rng(3);
    std::vector<Vec3> normals = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, -1, 0}, normalize(Vec3(1e-7f, 0, -1))};
    for (int i = 0; i < 1000; ++i) normals.push_back(sampleUniformSphere(u2(rng)));
    int bad = 0;
    for (Vec3 n : normals) {
        Frame f(n);
        bool ok = std::abs(length(f.s) - 1) < 1e-5f && std::abs(length(f.t) - 1) < 1e-5f &&
                  std::abs(dot(f.s, f.t)) < 1e-5f && std::abs(dot(f.s, n)) < 1e-5f && std::abs(dot(f.t, n)) < 1e-5f &&
                  near(cross(f.s, f.t), n, 1e-5f);
        Vec3 v = normalize(Vec3(0.3f, -0.7f, 0.2f));
        ok = ok && near(f.toWorld(f.toLocal(v)), v, 1e-5f) && near(f.toWorld(Vec3(0, 0, 1)), n, 1e-6f);
        bad += !ok;
    }
    CHECK(bad == 0);
}

TEST_CASE("sampling: distribution1d: frequencies match probability(i), zero weights never drawn", "[sampling][distribution]") {
    std::vector<double> weights = {0, 3, 0.5, 0, 0, 7, 1e-3, 2, 0};
    Distribution1D dist(weights);
    double total = 0;
    for (double w : weights) total += w;
    REQUIRE(dist.size() == weights.size());
    CHECK(near(dist.total(), total, 1e-12));
    double sum = 0;
    for (size_t i = 0; i < weights.size(); ++i) {
        CHECK(near(dist.probability(i), weights[i] / total, 1e-6, 1e-9));
        sum += dist.probability(i);
    }
    CHECK(near(sum, 1, 1e-6));

    // Joint distribution of (index, rescaled u): the index by its probability, and u
    // uniform in [0, 1) given the index.
    const int uBins = 20;
    std::vector<double> observed(weights.size() * uBins, 0), expected(weights.size() * uBins, 0);
    std::vector<double> counts(weights.size(), 0);
    Rng rng(11);
    size_t badU = 0;
    for (size_t k = 0; k < kSamples; ++k) {
        float u = rng.uniform();
        size_t i = dist.sample(u);
        if (i >= weights.size()) { ++badU; continue; }
        if (!(u >= 0 && u < 1)) { ++badU; continue; }
        counts[i] += 1;
        observed[i * uBins + std::min(uBins - 1, int(u * uBins))] += 1;
    }
    for (size_t i = 0; i < weights.size(); ++i)
        for (int b = 0; b < uBins; ++b) expected[i * uBins + b] = double(kSamples) * weights[i] / total / uBins;
    CHECK(badU == 0);
    std::vector<double> expectedCounts(weights.size());
    for (size_t i = 0; i < weights.size(); ++i) expectedCounts[i] = double(kSamples) * weights[i] / total;
    REQUIRE_CHI2(chi2::pearson(counts, expectedCounts));
    REQUIRE_CHI2(chi2::pearson(observed, expected));

    SECTION("u at the ends lands on a non-zero weight") {
        float u = 0;
        CHECK(dist.sample(u) == 1);
        CHECK(u == 0);
        u = 0x1.fffffep-1f;
        CHECK(dist.sample(u) == 7);
        CHECK((u >= 0 && u < 1));
        Distribution1D gap({1, 0, 1});
        u = 0.5f;  // exactly on the boundary of the zero-weight bin
        CHECK(gap.sample(u) == 2);
        CHECK(u == 0);
    }
}

TEST_CASE("sampling: chooseFirst: the first with probability p, u uniform again given the choice", "[sampling][distribution]") {
    const float p = 0.3f;
    const int uBins = 20;
    std::vector<double> observed(2 * uBins, 0), expected(2 * uBins, 0);
    Rng rng(12);
    size_t badU = 0;
    for (size_t k = 0; k < kSamples; ++k) {
        float u = rng.uniform();
        const int choice = chooseFirst(p, u) ? 0 : 1;
        if (!(u >= 0 && u < 1)) { ++badU; continue; }
        observed[size_t(choice * uBins + std::min(uBins - 1, int(u * uBins)))] += 1;
    }
    for (int b = 0; b < uBins; ++b) {
        expected[size_t(b)] = double(kSamples) * p / uBins;
        expected[size_t(uBins + b)] = double(kSamples) * (1 - p) / uBins;
    }
    CHECK(badU == 0);
    REQUIRE_CHI2(chi2::pearson(observed, expected));
    float u = 0x1.fffffep-1f;
    CHECK(!chooseFirst(p, u));
    CHECK(u < 1);
}

// =================================================================================
// Diffuse
// =================================================================================

TEST_CASE("sampling: diffuse: sample() directions follow pdf() and the weight is f |cos| / pdf", "[sampling][diffuse]") {
    Diffuse mat(Rgb(0.8f, 0.5f, 0.2f));
    Vec3 ng = normalize(Vec3(0.2f, -0.3f, 0.9f));
    struct Case {
        const char* name;
        Vec3 ns, wo;
    };
    Vec3 tilted = normalize(ng + Vec3(0.25f, 0.1f, 0));
    std::vector<Case> cases = {
        {"wo above, ns = ng", ng, normalize(Vec3(0.5f, 0.1f, 0.6f))},
        {"wo above, tilted ns", tilted, normalize(Vec3(-0.3f, 0.4f, 0.7f))},
        {"wo below the surface (two-sided)", ng, normalize(Vec3(0.1f, 0.6f, -0.5f))},
        {"wo below, tilted ns", tilted, normalize(Vec3(-0.4f, -0.2f, -0.6f))},
    };
    for (const Case& c : cases) {
        INFO(c.name);
        SurfaceHit hit = makeHit(Vec3(1, 2, 3), ng, c.ns);
        size_t badWeight = 0, badPdf = 0, wrongSide = 0;
        auto sample = [&](Rng& rng) -> std::optional<Vec3> {
            float uLobe = rng.uniform();
            auto s = mat.sample(hit, c.wo, uLobe, u2(rng), Transport::Radiance);
            if (!s) return std::nullopt;
            float pdf = mat.pdf(hit, c.wo, s->wi);
            if (!near(s->pdf, pdf, 1e-4) || s->specular) ++badPdf;
            Rgb expect = mat.eval(hit, c.wo, s->wi) * (std::abs(dot(s->wi, hit.ns)) / s->pdf);
            if (!near(s->weight, expect, 1e-4)) ++badWeight;
            if (dot(s->wi, hit.ng) * dot(c.wo, hit.ng) <= 0) ++wrongSide;
            return s->wi;
        };
        REQUIRE_CHI2(chi2::testDirections(kSamples, Frame(ng), -1, sample,
                                          [&](Vec3 w) { return mat.pdf(hit, c.wo, w); }));
        CHECK(badWeight == 0);
        CHECK(badPdf == 0);
        CHECK(wrongSide == 0);
    }
}

TEST_CASE("sampling: diffuse: eval is rho/pi on the side of wo, zero across the geometric normal, reciprocal",
          "[sampling][diffuse]") {
    Rgb rho(0.8f, 0.5f, 0.2f);
    Diffuse mat(rho);
    Vec3 ng = normalize(Vec3(0.2f, -0.3f, 0.9f));
    SurfaceHit flat = makeHit(Vec3(0, 0, 0), ng, ng);
    SurfaceHit bumpy = makeHit(Vec3(0, 0, 0), ng, normalize(ng + Vec3(0.3f, 0, 0.1f)));
    Rng rng(5);
    size_t badValue = 0, leaked = 0, notReciprocal = 0;
    for (int k = 0; k < 20000; ++k) {
        Vec3 wo = sampleUniformSphere(u2(rng)), wi = sampleUniformSphere(u2(rng));
        for (const SurfaceHit* h : {&flat, &bumpy}) {
            bool same = dot(wo, h->ng) * dot(wi, h->ng) > 0 && dot(wo, h->ns) * dot(wi, h->ns) > 0;
            Rgb f = mat.eval(*h, wo, wi);
            if (!near(f, same ? rho * float(1 / kPiD) : Rgb(0), 1e-6)) ++badValue;
            if (dot(wo, h->ng) * dot(wi, h->ng) < 0 && (!f.isBlack() || mat.pdf(*h, wo, wi) != 0)) ++leaked;
            if (!near(f, mat.eval(*h, wi, wo), 1e-7)) ++notReciprocal;
        }
    }
    CHECK(badValue == 0);
    CHECK(leaked == 0);
    CHECK(notReciprocal == 0);
    // both sides reflect: wo below gives the same value as wo above
    Vec3 up = normalize(Vec3(0.1f, 0.2f, 1)), up2 = normalize(Vec3(-0.3f, 0.1f, 1));
    Frame f(ng);
    CHECK(near(mat.eval(flat, f.toWorld(up), f.toWorld(up2)), rho * float(1 / kPiD), 1e-6));
    CHECK(near(mat.eval(flat, -f.toWorld(up), -f.toWorld(up2)), rho * float(1 / kPiD), 1e-6));
    CHECK(mat.eval(flat, f.toWorld(up), -f.toWorld(up2)).isBlack());
    CHECK(mat.kind() == Material::Kind::Diffuse);
}

TEST_CASE("sampling: one-sided diffuse and conductor: the front as two-sided, black from the back", "[sampling][diffuse]") {
    const Rgb rho(0.8f, 0.5f, 0.2f);
    Diffuse oneSided(rho, true), twoSided(rho);
    Conductor mirror(rho, true);
    Vec3 ng = normalize(Vec3(0.2f, -0.3f, 0.9f));
    SurfaceHit hit = makeHit(Vec3(0, 0, 0), ng, ng);
    Rng rng(9);
    size_t differs = 0, fromBack = 0;
    for (int k = 0; k < 20000; ++k) {
        Vec3 wo = sampleUniformSphere(u2(rng)), wi = sampleUniformSphere(u2(rng));
        if (dot(wo, ng) > 0) {
            differs += !near(oneSided.eval(hit, wo, wi), twoSided.eval(hit, wo, wi), 0) ||
                       oneSided.pdf(hit, wo, wi) != twoSided.pdf(hit, wo, wi) || !mirror.sample(hit, wo, 0.5f, u2(rng), Transport::Radiance);
        } else {
            fromBack += !oneSided.eval(hit, wo, wi).isBlack() || oneSided.pdf(hit, wo, wi) != 0 ||
                        oneSided.sample(hit, wo, 0.5f, u2(rng), Transport::Radiance) ||
                        mirror.sample(hit, wo, 0.5f, u2(rng), Transport::Importance);
        }
    }
    CHECK(differs == 0);
    CHECK(fromBack == 0);
}

// =================================================================================
// Dielectric and conductor
// =================================================================================

namespace {

/// The direction at angle theta (radians) from n, on n's side when theta < pi/2.
Vec3 atAngle(const Frame& f, double theta, double phi = 0.7) {
    return f.toWorld(fromSpherical(std::cos(theta), phi));
}

double sinAngle(Vec3 w, Vec3 n) { return length(cross(w, n)); }

}  // namespace

TEST_CASE("sampling: fresnel: normal incidence, reciprocity, Brewster, total internal reflection", "[sampling][dielectric]") {
    for (float eta : {1.33f, 1.5f, 2.4f}) {
        INFO("eta = " << eta);
        double r0 = std::pow((eta - 1.0) / (eta + 1.0), 2);
        CHECK(near(fresnelDielectric(1, eta), r0, 1e-5));
        CHECK(near(fresnelDielectric(-1, eta), r0, 1e-5));  // from inside
        CHECK(fresnelDielectric(0, eta) == 1);              // grazing
        // F is the same seen from either side of one refraction (Stokes)
        for (double ti : {0.1, 0.5, 0.9, 1.3}) {
            double st = std::sin(ti) / eta;
            double tt = std::asin(st);
            CHECK(near(fresnelDielectric(float(std::cos(ti)), eta), fresnelDielectric(float(-std::cos(tt)), eta), 1e-4,
                       1e-6));
        }
        // Brewster's angle: the parallel part vanishes, F = sin^2(ti - tt) / 2
        double tb = std::atan(double(eta)), tt = kPiD / 2 - tb;
        CHECK(near(fresnelDielectric(float(std::cos(tb)), eta), std::pow(std::sin(tb - tt), 2) / 2, 1e-4));
        // beyond the critical angle from inside: total internal reflection
        double critical = std::asin(1 / double(eta));
        CHECK(fresnelDielectric(float(-std::cos(critical + 0.01)), eta) == 1);
        CHECK(fresnelDielectric(float(-std::cos(critical - 0.01)), eta) < 1);
        CHECK(fresnelDielectric(1, 1) == 0);
    }
}

TEST_CASE("sampling: dielectric: reflection is picked with probability F, refraction obeys Snell", "[sampling][dielectric]") {
    const float eta = 1.5f;
    Dielectric glass(eta, 1.0f);
    SurfaceHit hit = makeHit(Vec3(0, 1, 0), Vec3(-0.2f, 0.4f, 0.9f), Vec3(-0.2f, 0.4f, 0.9f));
    Vec3 n = hit.ns;
    Frame f(n);
    const double critical = std::asin(1 / eta);
    struct Case {
        double theta;
        bool inside;
    };
    std::vector<Case> cases = {{0, false}, {0.3, false}, {0.8, false}, {1.2, false}, {1.5, false},
                               {0, true},  {0.4, true},  {critical - 0.02, true}};
    for (const Case& c : cases) {
        Vec3 wo = atAngle(f, c.theta);
        if (c.inside) wo = -wo;
        INFO("theta = " << c.theta << (c.inside ? " from inside" : " from outside"));
        float F = fresnelDielectric(dot(wo, n), eta);
        const int draws = 200000;
        int reflected = 0, badReflect = 0, badRefract = 0, badWeight = 0, badPdf = 0, missing = 0;
        double importanceWeight = 0;
        Rng rng(17);
        // transmitted side's IOR over the incident side's
        double etaRel = c.inside ? 1 / double(eta) : double(eta);
        for (int k = 0; k < draws; ++k) {
            float uLobe = rng.uniform();
            auto s = glass.sample(hit, wo, uLobe, u2(rng), Transport::Radiance);
            auto si = glass.sample(hit, wo, uLobe, u2(rng), Transport::Importance);
            if (!s || !si) { ++missing; continue; }
            importanceWeight += si->weight.average();
            if (!s->specular) ++badPdf;
            bool refl = dot(s->wi, n) * dot(wo, n) > 0;
            if (refl) {
                ++reflected;
                if (!near(s->wi, reflect(wo, n), 1e-5f)) ++badReflect;
                if (!near(s->weight, Rgb(1), 1e-6) || !near(si->weight, Rgb(1), 1e-6)) ++badWeight;
                if (!near(s->pdf, F, 1e-6)) ++badPdf;
            } else {
                // Snell: n_i sin_i = n_t sin_t, in the plane of incidence, tangent reversed
                double sinRatio = sinAngle(s->wi, n) / sinAngle(wo, n);
                bool snell = c.theta == 0 ? near(s->wi, -wo, 1e-5f) : near(sinRatio, 1 / etaRel, 1e-4);
                Vec3 tangentO = wo - n * dot(wo, n), tangentT = s->wi - n * dot(s->wi, n);
                snell = snell && near(tangentT, tangentO * float(-1 / etaRel), 1e-5f) && std::abs(length(s->wi) - 1) < 1e-5f;
                if (!snell) ++badRefract;
                if (!near(s->weight, Rgb(float(1 / (etaRel * etaRel))), 1e-5) || !near(si->weight, Rgb(1), 1e-6))
                    ++badWeight;
                if (!near(s->pdf, 1 - F, 1e-5)) ++badPdf;
            }
        }
        CHECK(missing == 0);
        CHECK(badReflect == 0);
        CHECK(badRefract == 0);
        CHECK(badWeight == 0);
        CHECK(badPdf == 0);
        double frac = double(reflected) / draws;
        CHECK(std::abs(frac - F) <= 5 * std::sqrt(F * (1 - F) / draws) + 1e-6);
        CHECK(near(importanceWeight / draws, 1, 1e-6));
    }
}

TEST_CASE("sampling: dielectric: total internal reflection beyond the critical angle", "[sampling][dielectric]") {
    const float eta = 1.5f;
    Dielectric glass(eta, 1.0f);
    Vec3 n = normalize(Vec3(0.3f, 0.1f, -0.8f));
    SurfaceHit hit = makeHit(Vec3(0, 0, 0), n, n);
    n = hit.ns;
    Frame f(n);
    const double critical = std::asin(1 / eta);
    for (double theta : {critical + 0.01, 1.0, 1.4}) {
        Vec3 wo = -atAngle(f, theta);  // inside: behind the front normal
        for (float uLobe : {0.0f, 0.5f, 0.999f, 0x1.fffffep-1f}) {
            auto s = glass.sample(hit, wo, uLobe, {0.5f, 0.5f}, Transport::Radiance);
            REQUIRE(s);
            CHECK(near(s->wi, reflect(wo, n), 1e-5f));
            CHECK(dot(s->wi, n) < 0);
            CHECK(near(s->weight, Rgb(1), 1e-6));
            CHECK(s->pdf == 1);
        }
        CHECK(!refract(wo, n, eta));
    }
}

TEST_CASE("sampling: dielectric: expected weight over wo and the lobe choice is 1 for importance", "[sampling][dielectric]") {
    Dielectric glass(1.5f, 1.0f);
    Vec3 n = normalize(Vec3(0.5f, 0.5f, 0.7f));
    SurfaceHit hit = makeHit(Vec3(0, 0, 0), n, n);
    n = hit.ns;
    Rng rng(23);
    double sumImportance = 0, sumRadianceTimesEta2 = 0;
    const int draws = 200000;
    for (int k = 0; k < draws; ++k) {
        Vec3 wo = sampleUniformSphere(u2(rng));
        float uLobe = rng.uniform();
        auto si = glass.sample(hit, wo, uLobe, {0, 0}, Transport::Importance);
        auto sr = glass.sample(hit, wo, uLobe, {0, 0}, Transport::Radiance);
        if (si) sumImportance += si->weight.average();
        if (sr) {
            bool refracted = dot(sr->wi, n) * dot(wo, n) < 0;
            double etaRel = dot(wo, n) > 0 ? 1.5 : 1 / 1.5;
            sumRadianceTimesEta2 += sr->weight.average() * (refracted ? etaRel * etaRel : 1);
        }
    }
    CHECK(near(sumImportance / draws, 1, 1e-5));
    CHECK(near(sumRadianceTimesEta2 / draws, 1, 1e-4));
}

TEST_CASE("sampling: dielectric: eta 1 passes straight through with weight 1", "[sampling][dielectric]") {
    Dielectric matched(1.33f, 1.33f);
    Vec3 n = normalize(Vec3(0.1f, -0.2f, 1));
    SurfaceHit hit = makeHit(Vec3(0, 0, 0), n, n);
    n = hit.ns;
    Rng rng(29);
    int bad = 0;
    for (int k = 0; k < 2000; ++k) {
        Vec3 wo = sampleUniformSphere(u2(rng));
        // At grazing angles float rounding in fresnelDielectric leaves F ~ 1e-5
        // instead of 0 (cos theta_t = sqrt(1 - sin^2) loses cos^2 when it is tiny).
        if (std::abs(dot(wo, n)) < 1e-2f) continue;
        for (Transport mode : {Transport::Radiance, Transport::Importance}) {
            auto s = matched.sample(hit, wo, rng.uniform(), u2(rng), mode);
            if (!s || !near(s->wi, -wo, 1e-5f) || !near(s->weight, Rgb(1), 1e-6) || s->pdf != 1) ++bad;
        }
    }
    CHECK(bad == 0);
}

TEST_CASE("sampling: fresnel: a conductor's reflectance at normal and grazing incidence, a mirror's and a dielectric's",
          "[sampling][conductor]") {
    for (auto [eta, k] : {std::pair{0.143f, 3.98f}, {1.66f, 9.22f}, {2.5f, 0.3f}}) {
        INFO("eta " << eta << " k " << k);
        // normal incidence: ((eta - 1)^2 + k^2) / ((eta + 1)^2 + k^2)
        CHECK(fresnelConductor(1, eta, k) == Approx(((eta - 1) * (eta - 1) + k * k) / ((eta + 1) * (eta + 1) + k * k)).epsilon(1e-5));
        CHECK(fresnelConductor(1e-4f, eta, k) == Approx(1).epsilon(2e-3));  // grazing: everything
        CHECK(fresnelConductor(-0.5f, eta, k) == fresnelConductor(0.5f, eta, k));
    }
    for (float c : {1.0f, 0.7f, 0.3f, 0.05f}) {
        CHECK(fresnelConductor(c, 0, 1) == Approx(1).epsilon(1e-6));  // Mitsuba's "none": the perfect mirror
        CHECK(fresnelConductor(c, 1.5f, 0) == Approx(fresnelDielectric(c, 1.5f)).epsilon(1e-4));  // no absorption
    }
}

TEST_CASE("sampling: dielectric: specular_reflectance and _transmittance colour their lobes only", "[sampling][dielectric]") {
    const Rgb r(0.7f, 0.6f, 0.5f), t(0.8f, 0.9f, 1);
    Dielectric plain(1.5f, 1), tinted(1.5f, 1, r, t);
    Vec3 n(0, 0, 1);
    SurfaceHit hit = makeHit(Vec3(0, 0, 0), n, n);
    Vec3 wo = normalize(Vec3(0.3f, 0.1f, 0.8f));
    for (float uLobe : {0.01f, 0.9f})  // reflection, then refraction: the lobe chosen by the plain Fresnel
        for (Transport mode : {Transport::Radiance, Transport::Importance}) {
            auto a = plain.sample(hit, wo, uLobe, {0.5f, 0.5f}, mode), b = tinted.sample(hit, wo, uLobe, {0.5f, 0.5f}, mode);
            REQUIRE((a && b));
            CHECK(near(a->wi, b->wi, 0));
            CHECK(a->pdf == b->pdf);
            CHECK(near(b->weight, a->weight * (uLobe < 0.5f ? r : t), 1e-6));
        }
}

TEST_CASE("sampling: thin dielectric: reflects with the sheet's total reflectance, else passes straight through",
          "[sampling][dielectric]") {
    ThinDielectric pane(1.5f, 1);
    const float r = 0.04f;  // ((1.5 - 1) / (1.5 + 1))^2 at normal incidence
    CHECK(pane.sheetReflectance(1) == Approx(r + (1 - r) * (1 - r) * r / (1 - r * r)).epsilon(1e-4));
    CHECK(pane.sheetReflectance(-1) == pane.sheetReflectance(1));
    Vec3 n = normalize(Vec3(0.1f, -0.2f, 1));
    SurfaceHit hit = makeHit(Vec3(0, 0, 0), n, n);
    Rng rng(31);
    int reflected = 0, bad = 0;
    const int draws = 200000;
    const Vec3 wo = normalize(Vec3(0.5f, 0.2f, 0.6f));
    const float expected = pane.sheetReflectance(dot(wo, hit.ns));
    for (int k = 0; k < draws; ++k) {
        auto s = pane.sample(hit, wo, rng.uniform(), u2(rng), Transport::Radiance);
        if (!s || s->weight.r != 1) ++bad;
        else if (near(s->wi, -wo, 1e-6f)) bad += std::abs(s->pdf - (1 - expected)) > 1e-6f;
        else reflected += near(s->wi, reflect(wo, hit.ns), 1e-5f);
    }
    CHECK(bad == 0);
    const double se = std::sqrt(expected * (1 - expected) / draws);
    CHECK(std::abs(double(reflected) / draws - expected) < 4 * se);
}

TEST_CASE("sampling: conductor: a named or given complex index reflects its Fresnel reflectance", "[sampling][conductor]") {
    const Rgb eta(0.143036f, 0.375307f, 1.44205f), k(3.983f, 2.38556f, 1.60336f);  // Mitsuba's Au
    Conductor gold(Rgb(0.9f), eta, k, false);
    Vec3 n(0, 0, 1);
    SurfaceHit hit = makeHit(Vec3(0, 0, 0), n, n);
    for (float c : {1.0f, 0.5f, 0.1f}) {
        Vec3 wo(std::sqrt(1 - c * c), 0, c);
        auto s = gold.sample(hit, wo, 0.5f, {0.5f, 0.5f}, Transport::Radiance);
        REQUIRE(s);
        CHECK(near(s->weight, Rgb(0.9f) * Rgb(fresnelConductor(c, eta.r, k.r), fresnelConductor(c, eta.g, k.g),
                                              fresnelConductor(c, eta.b, k.b)), 1e-6));
    }
    // the scene file's names are Mitsuba's
    auto scene = Scene::fromText("camera: {fov: 40}\nmaterials: {au: {type: conductor, material: Au}}\n"
                                 "shapes: [{type: sphere, material: au}]\n", "/tmp/c.yaml");
    REQUIRE(scene);
    for (const char* bad : {"{type: conductor, material: Unobtainium}", "{type: conductor, material: Au, eta: 1}"})
        CHECK_THROWS_AS(Scene::fromText("camera: {fov: 40}\nmaterials: {m: " + std::string(bad) + "}\nshapes: [{type: sphere, material: m}]\n",
                                        "/tmp/c.yaml"), SceneError);
}

TEST_CASE("sampling: conductor: mirror direction, weight = reflectance", "[sampling][conductor]") {
    Rgb rho(0.9f, 0.6f, 0.3f);
    Conductor metal(rho);
    Vec3 n = normalize(Vec3(-0.4f, 0.2f, 0.8f));
    SurfaceHit hit = makeHit(Vec3(0, 0, 0), n, n);
    n = hit.ns;
    Rng rng(31);
    int bad = 0;
    for (int k = 0; k < 2000; ++k) {
        Vec3 wo = sampleUniformSphere(u2(rng));
        auto s = metal.sample(hit, wo, rng.uniform(), u2(rng), Transport::Radiance);
        if (!s) { ++bad; continue; }
        bool ok = near(dot(s->wi, n), dot(wo, n), 1e-5, 1e-6) &&
                  near(s->wi - n * dot(s->wi, n), -(wo - n * dot(wo, n)), 1e-5f) &&
                  std::abs(length(s->wi) - 1) < 1e-5f && near(s->weight, rho, 1e-7) && s->specular;
        bad += !ok;
    }
    CHECK(bad == 0);
    CHECK(metal.eval(hit, n, n).isBlack());
    CHECK(metal.pdf(hit, n, n) == 0);
    CHECK(metal.isSpecular());
}

// =================================================================================
// Area lights
// =================================================================================

TEST_CASE("sampling: area light: sampleLi's pdf equals pdfLi and its directions follow it", "[sampling][lights]") {
    const Rgb Le(2, 3, 4);
    struct Case {
        const char* name;
        Shape shape;
        Vec3 ref;
    };
    std::vector<Case> cases;
    cases.push_back({"rectangle, from the front",
                     makeParallelogram(Vec3(-1, -0.5f, 0), Vec3(2, 0, 0.3f), Vec3(0, 1.5f, 0), Le, false),
                     Vec3(0.4f, -0.3f, 1.5f)});
    cases.push_back({"sphere", makeSphere(Vec3(0.5f, 0, -0.3f), 0.8f, Le), Vec3(-0.7f, 1.9f, 1.0f)});
    cases.push_back({"two-sided rectangle, from behind",
                     makeParallelogram(Vec3(-1, -0.5f, 0), Vec3(2, 0, 0.3f), Vec3(0, 1.5f, 0), Le, true),
                     Vec3(-0.2f, 0.6f, -1.2f)});
    for (Case& c : cases) {
        INFO(c.name);
        AreaLight light(c.shape);
        c.shape.light = &light;
        auto [frame, zMin] = viewCone(c.shape, c.ref);
        size_t badPdf = 0, badTarget = 0, badLi = 0, noHit = 0;
        auto sample = [&](Rng& rng) -> std::optional<Vec3> {
            Vec2 u = u2(rng);
            auto ls = light.sampleLi(c.ref, u, {rng.uniform(), 0.5f});
            if (!ls) return std::nullopt;
            auto h = intersect(c.shape, c.ref, ls->wi);
            if (!h) { ++noHit; return ls->wi; }
            // Grazing a sphere's silhouette, wi's float rounding moves the point a
            // long way along the ray: compare pointwise only away from it.
            if (std::abs(dot(h->ng, ls->wi)) < 0.05f) return ls->wi;
            if (!near(ls->pdf, light.pdfLi(c.ref, *h), 2e-3)) ++badPdf;
            if (!near(ls->pdf, expectedLiPdf(c.shape, light, c.ref, ls->wi), 2e-3)) ++badPdf;
            // the shadow ray ends just short of the light, on the side of ref
            // (its signed distance from the surface is the shape's offset, towards ref)
            double off = c.shape.offsetScale();
            double height;
            if (const auto* sp = std::get_if<Sphere>(&c.shape.geometry))
                height = length(ls->target - sp->center) - double(sp->radius);
            else
                height = dot(ls->target - h->p, h->ng) * (dot(c.ref - h->p, h->ng) > 0 ? 1 : -1);
            if (!near(height, off, 0.1, 5e-7) || length(ls->target - h->p) > 1e-4f || ls->infinite) ++badTarget;
            if (!near(ls->Li, Le, 1e-7) || ls->delta || !near(light.Le(*h, -ls->wi), Le, 1e-7)) ++badLi;
            return ls->wi;
        };
        REQUIRE_CHI2(chi2::testDirections(kSamples, frame, zMin, sample,
                                          [&](Vec3 w) { return expectedLiPdf(c.shape, light, c.ref, w); }));
        CHECK(badPdf == 0);
        CHECK(badTarget == 0);
        CHECK(badLi == 0);
        CHECK(noHit <= kSamples / 1000);  // rays grazing the silhouette may slip by in float
    }
}

TEST_CASE("sampling: area light: a one-sided light seen from behind gives nothing", "[sampling][lights]") {
    Shape shape = makeParallelogram(Vec3(-1, -0.5f, 0), Vec3(2, 0, 0), Vec3(0, 1.5f, 0), Rgb(1), false);
    AreaLight light(shape);
    Rng rng(37);
    int got = 0;
    for (int k = 0; k < 10000; ++k) got += bool(light.sampleLi(Vec3(0.1f, 0.2f, -1), u2(rng), {rng.uniform(), 0.5f}));
    CHECK(got == 0);
    SurfaceHit h = makeHit(Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(0, 0, 1));
    CHECK(light.Le(h, Vec3(0, 0, -1)).isBlack());
    CHECK(!light.Le(h, Vec3(0, 0, 1)).isBlack());
}

TEST_CASE("sampling: area light: sampleEmission starts on the surface, cosine about the normal, flux Le pi A",
          "[sampling][lights]") {
    const Rgb Le(1, 2, 0.5f);
    SECTION("rectangle, one-sided and two-sided") {
        Vec3 origin(-1, -0.5f, 0.2f), eu(2, 0, 0.3f), ev(0, 1.5f, 0);
        Vec3 front = normalize(cross(eu, ev));
        for (bool twoSided : {false, true}) {
            INFO((twoSided ? "two-sided" : "one-sided"));
            Shape shape = makeParallelogram(origin, eu, ev, Le, twoSided);
            AreaLight light(shape);
            double area = length(cross(eu, ev));
            REQUIRE(near(shape.area(), area, 1e-5));
            Rgb flux = Le * float(kPiD * area * (twoSided ? 2 : 1));
            CHECK(near(light.power(), flux, 1e-5));
            float off = shape.offsetScale();
            size_t badFlux = 0, offSurface = 0, wrongSide = 0;
            // position on the surface, by its (s, t) coordinates
            auto positions = chi2::test2D(
                chi2::Grid{0, 1, 0, 1, 25, 25}, kSamples,
                [&](Rng& rng) -> std::optional<Point2> {
                    Vec2 up = u2(rng), ud = u2(rng);
                    auto e = light.sampleEmission(up, ud, {rng.uniform(), 0.5f});
                    if (!e) return std::nullopt;
                    if (!near(e->flux, flux, 1e-5)) ++badFlux;
                    Vec3 rel = e->o - origin;
                    double h = dot(rel, front);
                    if (!(std::abs(std::abs(h) - off) <= 0.05 * off + 1e-6)) ++offSurface;
                    if (h * dot(e->d, front) <= 0 || (!twoSided && h < 0)) ++wrongSide;
                    // solve rel = s eu + t ev in the plane
                    Vec3 inPlane = rel - front * float(h);
                    double uu = dot(eu, eu), uv = dot(eu, ev), vv = dot(ev, ev);
                    double pu = dot(inPlane, eu), pv = dot(inPlane, ev), det = uu * vv - uv * uv;
                    return Point2{(pu * vv - pv * uv) / det, (pv * uu - pu * uv) / det};
                },
                [](double, double) { return 1.0; });
            REQUIRE_CHI2(positions);
            CHECK(badFlux == 0);
            CHECK(offSurface == 0);
            CHECK(wrongSide == 0);
            // directions: cos / pi about the front normal, or |cos| / (2 pi) on both sides
            REQUIRE_CHI2(chi2::testDirections(
                kSamples, Frame(front), -1,
                [&](Rng& rng) -> std::optional<Vec3> {
                    Vec2 up = u2(rng), ud = u2(rng);
                    auto e = light.sampleEmission(up, ud, {rng.uniform(), 0.5f});
                    if (!e) return std::nullopt;
                    return e->d;
                },
                [&](Vec3 w) {
                    double c = dot(w, front);
                    return twoSided ? std::abs(c) / (2 * kPiD) : std::max(0.0, c) / kPiD;
                }));
        }
    }
    SECTION("sphere") {
        Vec3 center(0.3f, -0.2f, 1);
        float radius = 0.7f;
        Shape shape = makeSphere(center, radius, Le);
        AreaLight light(shape);
        Rgb flux = Le * float(kPiD * 4 * kPiD * radius * radius);
        CHECK(near(light.power(), flux, 1e-5));
        size_t badFlux = 0, offSurface = 0;
        float off = shape.offsetScale();
        auto emit = [&](Rng& rng) {
            Vec2 up = u2(rng), ud = u2(rng);
            return light.sampleEmission(up, ud, {rng.uniform(), 0.5f});
        };
        REQUIRE_CHI2(chi2::testDirections(
            kSamples, Frame(Vec3(0, 0, 1)), -1,
            [&](Rng& rng) -> std::optional<Vec3> {
                auto e = emit(rng);
                if (!e) return std::nullopt;
                if (!near(e->flux, flux, 1e-5)) ++badFlux;
                if (!(std::abs(length(e->o - center) - radius - off) <= 0.05 * off + 1e-6)) ++offSurface;
                return normalize(e->o - center);
            },
            [](Vec3) { return 1 / (4 * kPiD); }));
        CHECK(badFlux == 0);
        CHECK(offSurface == 0);
        // directions relative to the outward normal at the origin
        REQUIRE_CHI2(chi2::testDirections(
            kSamples, Frame(Vec3(0, 0, 1)), -1,
            [&](Rng& rng) -> std::optional<Vec3> {
                auto e = emit(rng);
                if (!e) return std::nullopt;
                return Frame(normalize(e->o - center)).toLocal(e->d);
            },
            [](Vec3 w) { return cosineHemispherePdf(w.z); }));
    }
}

// =================================================================================
// Point and spot lights
// =================================================================================

TEST_CASE("sampling: point light: emission uniform on the sphere with flux I 4 pi", "[sampling][lights]") {
    Vec3 pos(1, -2, 0.5f);
    Rgb I(3, 2, 1);
    PointLight light(pos, I);
    Rgb flux = I * float(4 * kPiD);
    size_t bad = 0;
    REQUIRE_CHI2(chi2::testDirections(
        kSamples, Frame(normalize(Vec3(0.2f, 0.9f, -0.1f))), -1,
        [&](Rng& rng) -> std::optional<Vec3> {
            Vec2 up = u2(rng), ud = u2(rng);
            auto e = light.sampleEmission(up, ud, {rng.uniform(), 0.5f});
            if (!e) return std::nullopt;
            if (!near(e->flux, flux, 1e-5) || !near(e->o, pos, 0)) ++bad;
            return e->d;
        },
        [](Vec3) { return 1 / (4 * kPiD); }));
    CHECK(bad == 0);
    CHECK(near(light.power(), flux, 1e-6));
    Vec3 ref(0, 0, 0);
    auto ls = light.sampleLi(ref, {0.3f, 0.3f}, {0.5f, 0.5f});
    REQUIRE(ls);
    CHECK(near(ls->wi, normalize(pos - ref), 1e-6f));
    CHECK(near(ls->Li, I / lengthSquared(pos - ref), 1e-6));
    CHECK(ls->delta);
    CHECK(ls->pdf == 1);
    CHECK(near(ls->target, pos, 0));
}

TEST_CASE("sampling: spot light: emission uniform in the cutoff cone, linear falloff, power", "[sampling][lights]") {
    Vec3 pos(0.5f, 1, -1), target(1, -1, 2);
    Vec3 axis = normalize(target - pos);
    Rgb I(2, 1, 4);
    for (auto [cutoffDeg, beamDeg] : {std::pair{30.0, 20.0}, std::pair{60.0, 10.0}, std::pair{25.0, 25.0}}) {
        INFO("cutoff " << cutoffDeg << ", beam " << beamDeg);
        SpotLight light(pos, target, I, float(cutoffDeg), float(beamDeg));
        const double c = cutoffDeg * kPiD / 180, b = beamDeg * kPiD / 180;
        auto expectedFalloff = [&](Vec3 w) {
            double theta = std::acos(std::clamp(double(dot(w, axis)), -1.0, 1.0));
            return theta <= b ? 1.0 : (theta >= c ? 0.0 : (c - theta) / (c - b));
        };
        // falloff: 1 inside the beam, 0 outside the cutoff, linear in angle between
        Frame f(axis);
        size_t badFalloff = 0;
        for (int k = 0; k <= 100; ++k) {
            double theta = k * (kPiD / 2) / 100;
            if (std::abs(theta - b) < 1e-3 || std::abs(theta - c) < 1e-3) continue;
            Vec3 w = atAngle(f, theta, 0.3 * k);
            if (!near(light.falloff(w), expectedFalloff(w), 1e-3, 1e-4)) ++badFalloff;
        }
        CHECK(badFalloff == 0);
        CHECK(light.falloff(axis) == 1);
        CHECK(light.falloff(-axis) == 0);
        if (c > b) CHECK(near(light.falloff(atAngle(f, (b + c) / 2)), 0.5, 1e-3));
        // emission directions, uniform in the cone; flux I falloff / pdf
        const double conePdf = 1 / (2 * kPiD * (1 - std::cos(c)));
        size_t badFlux = 0;
        double sumFlux = 0, sumFlux2 = 0;
        size_t n = 0;
        REQUIRE_CHI2(chi2::testDirections(
            kSamples, f, std::cos(c) - 0.05 * (1 - std::cos(c)),
            [&](Rng& rng) -> std::optional<Vec3> {
                Vec2 up = u2(rng), ud = u2(rng);
                auto e = light.sampleEmission(up, ud, {rng.uniform(), 0.5f});
                ++n;
                if (!e) return std::nullopt;
                Rgb expect = I * float(expectedFalloff(e->d) / conePdf);
                if (!near(e->flux, expect, 1e-3, 1e-3) || !near(e->o, pos, 0)) ++badFlux;
                double v = e->flux.g;
                sumFlux += v;
                sumFlux2 += v * v;
                return e->d;
            },
            [&](Vec3 w) { return dot(w, axis) > std::cos(c) ? conePdf : 0.0; }));
        CHECK(badFlux == 0);
        // the mean flux of the emitted rays is I times the integral of the falloff,
        // and power() returns that integral
        double exactIntegral = c > b ? 2 * kPiD * (1 - (std::sin(c) - std::sin(b)) / (c - b)) : 2 * kPiD * (1 - std::cos(c));
        double mean = sumFlux / n, se = std::sqrt((sumFlux2 / n - mean * mean) / n);
        CHECK(std::abs(mean - I.g * exactIntegral) < 5 * se + 1e-9);
        CHECK(near(light.power(), I * float(exactIntegral), 1e-4));
        // sampleLi: intensity towards ref times the falloff, over d^2
        for (double theta : {0.5 * b, 0.5 * (b + c), 1.2 * c}) {
            Vec3 ref = pos + atAngle(f, theta, 1.1) * 2.5f;
            auto ls = light.sampleLi(ref, {0.5f, 0.5f}, {0.5f, 0.5f});
            double fo = expectedFalloff(normalize(ref - pos));
            if (fo == 0) {
                CHECK(!ls);
                continue;
            }
            REQUIRE(ls);
            CHECK(near(ls->Li, I * float(fo / 6.25), 2e-3));
            CHECK(near(ls->wi, normalize(pos - ref), 1e-6f));
            CHECK(ls->delta);
        }
    }
}

// =================================================================================
// Lights at infinity
// =================================================================================

namespace {

/// Checks that o lies on the disk of radius R behind the scene sphere as seen along d,
/// and returns its coordinates on the unit disk (in d's Frame).
std::optional<Point2> diskCoordinates(const SceneSphere& s, Vec3 o, Vec3 d, size_t& off) {
    Vec3 rel = (o - s.center) / s.radius;
    if (!near(dot(rel, d), -1, 1e-4)) ++off;
    Frame f(d);
    return Point2{dot(rel, f.s), dot(rel, f.t)};
}

const chi2::Grid kUnitDisk{-1, 1, -1, 1, 24, 24};
double unitDiskPdf(double x, double y) { return x * x + y * y < 1 ? 1 / kPiD : 0; }

}  // namespace

TEST_CASE("sampling: directional light: origins on the disk behind the scene, flux E pi R^2", "[sampling][lights]") {
    SceneSphere sphere{Vec3(1, 2, -1), 3.5f};
    Rgb E(0.5f, 1, 2);
    Vec3 dir = normalize(Vec3(0.3f, -1, 0.2f));
    DirectionalLight light(Vec3(0.3f, -1, 0.2f) * 4.0f, E);
    light.setSceneSphere(sphere);
    Rgb flux = E * float(kPiD * 3.5 * 3.5);
    size_t off = 0, bad = 0;
    REQUIRE_CHI2(chi2::test2D(
        kUnitDisk, kSamples,
        [&](Rng& rng) -> std::optional<Point2> {
            Vec2 up = u2(rng), ud = u2(rng);
            auto e = light.sampleEmission(up, ud, {rng.uniform(), 0.5f});
            if (!e) return std::nullopt;
            if (!near(e->d, dir, 1e-6f) || !near(e->flux, flux, 1e-5)) ++bad;
            return diskCoordinates(sphere, e->o, e->d, off);
        },
        unitDiskPdf));
    CHECK(off == 0);
    CHECK(bad == 0);
    CHECK(near(light.power(), flux, 1e-5));
    auto ls = light.sampleLi(Vec3(0, 0, 0), {0.2f, 0.7f}, {0.1f, 0.5f});
    REQUIRE(ls);
    CHECK(near(ls->wi, -dir, 1e-6f));
    CHECK(near(ls->Li, E, 1e-7));
    CHECK((ls->delta && ls->infinite && ls->pdf == 1));
}

TEST_CASE("sampling: constant environment: uniform directions, disk origins, flux L 4 pi pi R^2", "[sampling][lights]") {
    SceneSphere sphere{Vec3(-1, 0.5f, 2), 2.0f};
    Rgb L(0.25f, 0.5f, 1);
    ConstantEnvironment env(L);
    env.setSceneSphere(sphere);
    Rgb flux = L * float(4 * kPiD * kPiD * 4);
    size_t off = 0, bad = 0;
    auto emit = [&](Rng& rng) {
        Vec2 up = u2(rng), ud = u2(rng);
        return env.sampleEmission(up, ud, {rng.uniform(), 0.5f});
    };
    REQUIRE_CHI2(chi2::testDirections(
        kSamples, Frame(normalize(Vec3(1, 1, 1))), -1,
        [&](Rng& rng) -> std::optional<Vec3> {
            auto e = emit(rng);
            if (!e) return std::nullopt;
            if (!near(e->flux, flux, 1e-5)) ++bad;
            return e->d;
        },
        [](Vec3) { return 1 / (4 * kPiD); }));
    REQUIRE_CHI2(chi2::test2D(
        kUnitDisk, kSamples,
        [&](Rng& rng) -> std::optional<Point2> {
            auto e = emit(rng);
            if (!e) return std::nullopt;
            return diskCoordinates(sphere, e->o, e->d, off);
        },
        unitDiskPdf));
    CHECK(off == 0);
    CHECK(bad == 0);
    CHECK(near(env.power(), flux, 1e-5));
    CHECK(near(env.Le(Vec3(0, 0, 1)), L, 0));
    // sampleLi: directions uniform, at pdfLi
    size_t badLi = 0;
    Vec3 ref(0.3f, 0.2f, 0.1f);
    REQUIRE_CHI2(chi2::testDirections(
        kSamples, Frame(Vec3(0, 0, 1)), -1,
        [&](Rng& rng) -> std::optional<Vec3> {
            Vec2 u = u2(rng);
            auto ls = env.sampleLi(ref, u, {rng.uniform(), 0.5f});
            if (!ls) return std::nullopt;
            if (!near(ls->pdf, ConstantEnvironment::pdfLi(), 1e-6) || !near(ls->Li, L, 0) || !ls->infinite || ls->delta)
                ++badLi;
            return ls->wi;
        },
        [](Vec3) { return double(ConstantEnvironment::pdfLi()); }));
    CHECK(badLi == 0);
    CHECK(near(ConstantEnvironment::pdfLi(), 1 / (4 * kPiD), 1e-6));
}

TEST_CASE("sampling: environment map: directions follow pdfDirection, wherever it shines, flux L / p pi R^2",
          "[sampling][lights]") {
    // A 24 x 9 map: a dim sky of random colours, a bright sun of 3 x 2 texels, a
    // black band (where the bilinear light fades out next to it, the density must
    // not vanish), turned off the axes.
    RgbImage image;
    image.width = 24;
    image.height = 9;
    Rng texels(5, 1);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            Rgb c(0.1f + 0.2f * texels.uniform(), 0.2f + 0.2f * texels.uniform(), 0.3f + 0.3f * texels.uniform());
            if (y == 6) c = Rgb(0);
            if (x >= 5 && x < 8 && (y == 2 || y == 3)) c = Rgb(40, 30, 20);
            image.texels.push_back(c);
        }
    const Transform turn = Transform::rotate({0, 0, 1}, 30) * Transform::rotate({1, 0, 0}, -50);
    EnvironmentMap env(std::make_shared<const RgbImage>(image), 1.5f, turn);
    const SceneSphere sphere{Vec3(0.5f, -1, 2), 1.5f};
    env.setSceneSphere(sphere);
    size_t badLi = 0, unsupported = 0;
    const Vec3 ref(0.1f, 0.2f, 0.3f);
    REQUIRE_CHI2(chi2::testDirections(
        kSamples, Frame(normalize(Vec3(0.2f, 0.7f, -0.3f))), -1,
        [&](Rng& rng) -> std::optional<Vec3> {
            auto ls = env.sampleLi(ref, u2(rng), {rng.uniform(), 0.5f});
            if (!ls) return std::nullopt;
            if (!near(ls->pdf, env.pdfDirection(ls->wi), 2e-3 * ls->pdf) || !near(ls->Li, env.Le(ls->wi), 1e-6) ||
                !ls->infinite || ls->delta)
                ++badLi;
            return ls->wi;
        },
        [&](Vec3 w) { return double(env.pdfDirection(w)); }, 7, 40, 80));
    CHECK(badLi == 0);
    // The radiance over the sphere by quadrature (Le alone), against the mean flux
    // of forward rays, Le / (p(w) p(y)); every direction that shines has a density.
    double integral = 0;
    const int n = 1200;
    Rng rng(9, 2);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < 2 * n; ++j) {
            const double z = -1 + 2 * (i + 0.5) / n, phi = 2 * kPiD * (j + 0.5) / (2 * n), r = std::sqrt(1 - z * z);
            const Vec3 w{float(r * std::cos(phi)), float(r * std::sin(phi)), float(z)};
            const Rgb L = env.Le(w);
            integral += L.g * (4 * kPiD / (2.0 * n * n));
            if (L.g > 0 && !(env.pdfDirection(w) > 0)) ++unsupported;
        }
    CHECK(unsupported == 0);
    double sum = 0, sum2 = 0;
    const int emitted = 400000;
    for (int k = 0; k < emitted; ++k) {
        auto e = env.sampleEmission(u2(rng), u2(rng), {rng.uniform(), 0.5f});
        const double flux = e ? e->flux.g : 0;
        sum += flux;
        sum2 += flux * flux;
    }
    const double mean = sum / emitted, se = std::sqrt((sum2 / emitted - mean * mean) / emitted);
    const double expected = integral * kPiD * sphere.radius * sphere.radius;
    INFO("mean flux " << mean << " +- " << se << ", expected " << expected);
    CHECK(se < 0.005 * expected);  // the power to see 2 %
    CHECK(std::abs(mean - expected) < 4 * se);
    CHECK(env.power().g == Approx(expected).epsilon(0.02));  // corner means: light selection only
}

// =================================================================================
// Light selection
// =================================================================================

TEST_CASE("sampling: light sampler: picks lights in proportion to the luminance of power()", "[sampling][lights]") {
    PointLight a(Vec3(0, 0, 0), Rgb(1, 1, 1));
    PointLight b(Vec3(1, 0, 0), Rgb(2, 0, 0));  // red: luminance weighs it low
    PointLight black(Vec3(2, 0, 0), Rgb(0));
    SpotLight spot(Vec3(0, 1, 0), Vec3(0, 0, 0), Rgb(0, 0, 30), 40, 20);
    DirectionalLight sun(Vec3(0, -1, 0), Rgb(0.2f));
    sun.setSceneSphere({Vec3(0, 0, 0), 2});
    ConstantEnvironment sky(Rgb(0.01f, 0.02f, 0.05f));
    sky.setSceneSphere({Vec3(0, 0, 0), 2});
    Shape rect = makeParallelogram(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Rgb(0.5f), true);
    AreaLight area(rect);
    std::vector<const Light*> lights = {&a, &black, &b, &spot, &sun, &sky, &area};
    LightSampler sampler(lights);
    REQUIRE(!sampler.empty());
    double total = 0;
    for (const Light* l : lights) total += luminance(l->power());
    CHECK(sampler.probability(&black) == 0);
    PointLight stranger(Vec3(0, 0, 0), Rgb(1));
    CHECK(sampler.probability(&stranger) == 0);
    std::vector<double> observed(lights.size(), 0), expected(lights.size(), 0);
    for (size_t i = 0; i < lights.size(); ++i) {
        double p = luminance(lights[i]->power()) / total;
        CHECK(near(sampler.probability(lights[i]), p, 1e-5, 1e-9));
        expected[i] = p * double(kSamples);
    }
    Rng rng(41);
    size_t badProbability = 0, badU = 0;
    for (size_t k = 0; k < kSamples; ++k) {
        float u = rng.uniform();
        auto [light, p] = sampler.sample(u);
        auto it = std::find(lights.begin(), lights.end(), light);
        if (it == lights.end()) { ++badProbability; continue; }
        if (p != sampler.probability(light)) ++badProbability;
        if (!(u >= 0 && u < 1)) ++badU;
        observed[size_t(it - lights.begin())] += 1;
    }
    CHECK(badProbability == 0);
    CHECK(badU == 0);
    CHECK(observed[1] == 0);
    REQUIRE_CHI2(chi2::pearson(observed, expected));
}

TEST_CASE("sampling: pixel filter: film positions follow pdf(), inside the film and cut at its edges", "[sampling][filter]") {
    const int width = 7, height = 5;
    for (const PixelFilter& filter : {PixelFilter(PixelFilter::Type::Gaussian, 2, 0.5), PixelFilter(PixelFilter::Type::Tent, 1),
                                      PixelFilter(PixelFilter::Type::Box, 1.5)}) {
        PixelFilter f = filter;
        f.prepare(width, height);
        for (auto pixel : {std::pair{3, 2}, {0, 4}}) {  // a pixel of the middle; the bottom-left corner
            const int px = pixel.first, py = pixel.second;  // (lambdas capture no structured bindings in clang 14)
            INFO("filter " << int(f.type()) << " radius " << f.radius() << ", pixel " << px << ", " << py);
            const double r = f.radius();
            REQUIRE_CHI2(chi2::test2D(
                chi2::Grid{px + 0.5 - r, px + 0.5 + r, py + 0.5 - r, py + 0.5 + r, 24, 24}, kSamples,
                [&](Rng& rng) -> std::optional<Point2> {
                    PixelFilter::Sample s = f.sample(px, py, u2(rng));
                    if (s.x < 0 || s.x > width || s.y < 0 || s.y > height) return std::nullopt;  // off the film: fails
                    return Point2{s.x, s.y};
                },
                [&](double x, double y) { return f.pdf(px, py, x, y); }));
        }
    }
}
