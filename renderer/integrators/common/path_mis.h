// Multiple importance sampling of the paths that spbpm-mis samples three ways.
// Its backward path leaves a photon at its first non-specular vertex x_1 and goes
// on from there as the path tracer. A path x_1 ... x_k whose emitter x_k lies at
// least two segments beyond x_1 (k >= 3) is then sampled by
//   U  the backward path going on until it hits the emitter (BSDF or phase sampling),
//   N  the backward path going on to x_{k-1} and sampling the light there,
//   M  a forward ray from x_k that lands in (or passes through) x_1's kernel: the merge,
// with densities, the camera's part up to x_1 being common to all three and left out,
//   P_U = prod_{i=2..k} fwd_i,   P_N = prod_{i=2..k-1} fwd_i * nee_k,   P_M = A N prod_{i=1..k} rev_i.
// fwd_i is the density of x_i sampled from x_{i-1} by the backward path, rev_i that
// of x_i sampled from x_{i+1} by the forward ray (rev_k: the light's emission, its
// choice included), nee_k light sampling's, A the kernel's area (pi r^2 for a volume
// photon, whose beams have a 2D kernel) and N the forward rays the iteration plans.
// Each contribution takes the balance heuristic's weight P_t / (P_U + P_N + P_M).
//
// Per unit area, fwd_i = p(w) |cos_i| / d^2 with p the direction's density and cos_i
// at the geometric normal; a collision in a medium has p(w) / d^2, and the beam at
// x_1 has rev_1 = p(w) / d^2 per unit area across it. Transmittance and collision
// densities are left out: they are the same in every technique, and leaving them
// out of all three keeps the weights a partition of unity (for any path they sum
// to 1 over the techniques), so the estimate stays unbiased whatever they are.
// At a specular vertex both directions' densities are its lobe's probability.
//
// Each half keeps a running quantity along its own path (as SmallVCM's
// vertexcm.hxx does): the forward ray (P_U + P_N) / P_M without the camera's
// density at x_1, the backward path P_M / P_U without the light's factors at x_k.
#pragma once
#include <cmath>
#include "lights/light.h"

namespace spbpm {

/// 1 / (1 + ratio): a technique's balance-heuristic weight from the ratio of the
/// other techniques' densities to its own (0 where that is not finite).
inline float balanceWeight(double othersOverOwn) {
    return othersOverOwn < INFINITY ? float(1 / (1 + othersOverOwn)) : 0.0f;
}

/// The forward ray's half.
class ForwardRayMis {
public:
    /// At the first vertex the forward ray reaches from the light (pick: the
    /// light's choice), at distance^2 d2, cosIn its |cos| there (1 in a medium);
    /// nonSpecular: light sampling could connect this vertex to the light.
    void arriveFromLight(const EmissionDensity& e, float pick, double d2, float cosIn, bool nonSpecular) {
        const double light = double(e.position) * e.direction * cosIn;  // rev_{k-1} rev_k / pick, d^2 aside
        a_ = double(e.cosine) / (pick * light);
        b_ = nonSpecular ? double(e.lightSampling) * (e.atInfinity ? 1.0 : d2) / light : 0.0;
    }
    /// The forward ray leaves the vertex it reached: pdfLight is the density of its
    /// direction, pdfCamera that of the reverse (a backward path sampling the
    /// direction the forward ray came from), cosOut its |cos| (1 in a medium).
    /// delta: it left by a delta lobe of a surface that also has others (a smooth
    /// plastic's mirror, a mask's hole), which light sampling there cannot draw.
    void scatter(float pdfLight, float pdfCamera, float cosOut, bool delta = false) {
        carried_ = (double(pdfCamera) * a_ + (delta ? 0.0 : b_)) * cosOut / pdfLight;
    }
    /// Reaches the next vertex, with |cos| cosIn there (1 in a medium).
    void arrive(float cosIn) {
        a_ = carried_ / cosIn;
        b_ = 0;
    }
    /// What a surface hit takes to its merges: (P_U + P_N) / P_M = p_1 a / (A N).
    float atVertex() const { return float(a_); }
    /// What a beam leaving the last vertex takes: its rev_1 has no cosine.
    float alongSegment() const { return float(carried_); }

private:
    double a_ = 0, b_ = 0, carried_ = 0;
};

/// The weight of a merge: pdfCamera the density with which the photon's backward
/// path samples the direction the forward ray arrives from, light the forward
/// ray's atVertex() (or alongSegment() for a beam), mergeDensity A N.
inline float mergeWeight(float pdfCamera, float light, float mergeDensity) {
    return balanceWeight(double(pdfCamera) * light / mergeDensity);
}

/// The backward path's half, from its photon on.
class BackwardPathMis {
public:
    /// At the photon: A N (0: no photon, plain path-tracer weights), the density
    /// of the direction it goes on in, and |cos| of it there (1 in a medium).
    void leavePhoton(double mergeDensity, float pdf, float cosOut) {
        mergeDensity_ = mergeDensity;
        pending_ = mergeDensity / pdf;
        cosOut_ = cosOut;
        beyond_ = 0;
    }
    bool active() const { return mergeDensity_ > 0; }
    /// Reaches its next vertex at `distance`, |cos| cosIn there (1 in a medium);
    /// atInfinity: it escaped, to the environment (solid-angle measure).
    void arrive(double distance, float cosIn, bool atInfinity) {
        if (!active()) return;
        const double d2 = atInfinity ? 1.0 : distance * distance;
        c_ = pending_ * d2 / cosIn;
        h_ = cosOut_ / d2;
        ++beyond_;
    }
    /// Leaves the vertex: pdfCamera the density of its direction, pdfLight that of
    /// the reverse, cosOut its |cos| (1 in a medium).
    void scatter(float pdfCamera, float pdfLight, float cosOut) {
        if (!active()) return;
        pending_ = c_ * pdfLight * h_ / pdfCamera;
        cosOut_ = cosOut;
    }
    /// Whether an emitter hit here, or light sampled here, can also be merged.
    bool emissionMerges() const { return active() && beyond_ >= 2; }
    bool lightSampleMerges() const { return active() && beyond_ >= 1; }
    /// P_M / P_U for the emitter just hit (emissionMerges()): e its density towards
    /// the previous vertex, pick its choice.
    double emissionRatio(const EmissionDensity& e, float pick) const {
        return c_ * pick * e.position * e.direction * h_;
    }
    /// P_M / P_N for light sampled here (lightSampleMerges()): pdfLight the density
    /// of a forward ray arriving along it leaving towards the previous vertex,
    /// cosToLight |cos| of it here (1 in a medium).
    double lightSampleRatio(const LightSample& ls, float pdfLight, float cosToLight) const {
        const EmissionDensity& e = ls.density;
        const double geometry = cosToLight / (e.atInfinity ? 1.0 : double(ls.distance2));
        return c_ * pdfLight * h_ * e.position * e.direction * geometry / e.lightSampling;
    }

private:
    double mergeDensity_ = 0, pending_ = 0, c_ = 0, h_ = 0;
    float cosOut_ = 0;
    int beyond_ = 0;  // vertices reached since the photon
};

}  // namespace spbpm
