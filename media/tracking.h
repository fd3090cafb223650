// Tracking through a medium against its majorant pieces (see majorant.h).
//
// Free flights: delta tracking (Woodcock 1965). Tentative collisions are drawn at
// rate mu; one at x is real with probability P, null otherwise. With grey
// extinction P = sigma_t(x) / mu and no weight is needed. With chromatic
// extinction this is spectral tracking (Kutz et al. 2017): P is the history-aware
// average  avg(sigma_t beta) / (avg(sigma_t beta) + avg(sigma_n beta)),  sigma_n = mu - sigma_t,
// and the path throughput beta takes the weight sigma_t / (mu P) at a real
// collision or sigma_n / (mu (1 - P)) at a null one, which keeps every channel
// unbiased. Either way the distance to the first real collision is distributed
// so that reaching distance t without one happens with probability T(t) (per
// channel, in expectation with the weights), which is why a forward ray's segment
// that ends at its collision estimates transmittance without a T factor.
//
// Transmittance: ratio tracking (Cramer 1978; Novak et al. 2014): T = prod over
// tentative collisions of sigma_n(x) / mu, with Russian roulette once T is small.
//
// Emission (the collision estimator, as pbrt-v4's volumetric path tracer): both
// walks can call a function at every tentative collision with the weight held
// just before it (beta, or the running T). Tentative collisions come at rate mu,
// and that weight's expectation at distance t is T(t) in every channel, so
//   E[ sum over tentative collisions of weight * sigma_a Le / mu ] = integral of T sigma_a Le dt,
// the emission the ray gathers.
#pragma once
#include "core/random.h"
#include "media/medium.h"

namespace spbpm {

struct FreeFlight {
    bool collided = false;  // a real collision at distance t; otherwise the ray passed tMax
    float t = 0;
    MediumCoefficients at;  // the coefficients there
};

/// Calls f(t, mu, coefficients, sigmaN) at each tentative collision along o + t d (drawn at rate
/// mu on each majorant piece, sigmaN = mu - sigma_t there) until f returns false.
/// Returns false when f stopped the walk, true when it reached tMax.
template <typename F>
bool forEachTentativeCollision(const Medium& medium, Vec3 o, Vec3 d, float tMax, Rng& rng, F&& f) {
    MajorantIterator pieces = medium.majorants(o, d, tMax);
    MajorantPiece piece;
    while (pieces.next(piece)) {
        if (!(piece.mu > 0)) continue;
        for (float t = piece.t0;;) {
            t -= std::log1p(-rng.uniform()) / piece.mu;
            if (!(t < piece.t1)) break;
            MediumCoefficients c = medium.at(o + d * t);
            Rgb sigmaN(std::max(0.0f, piece.mu - c.sigmaT.r), std::max(0.0f, piece.mu - c.sigmaT.g),
                       std::max(0.0f, piece.mu - c.sigmaT.b));
            if (!f(t, piece.mu, c, sigmaN)) return false;
        }
    }
    return true;
}

/// Samples the first real collision along o + t d (d unit) before tMax, updating
/// beta with the spectral-tracking weights. onPiece(t0, t1, beta) is called for
/// each stretch of the flight over which beta is constant, in order, the last one
/// ending at the collision (or at tMax), before beta takes the collision's weight.
/// On a collision beta does not yet include the albedo: scattering there
/// multiplies by sigma_s / sigma_t (see albedo()). onTentative(t, mu, c, beta)
/// sees every tentative collision, real or null, before its weight.
template <typename OnPiece, typename OnTentative>
FreeFlight sampleFreeFlight(const Medium& medium, Vec3 o, Vec3 d, float tMax, Rng& rng, Rgb& beta, OnPiece&& onPiece,
                            OnTentative&& onTentative) {
    FreeFlight flight;
    float start = 0;  // where the current constant-beta stretch began
    bool passed = forEachTentativeCollision(medium, o, d, tMax, rng, [&](float t, float mu, const MediumCoefficients& c, Rgb sigmaN) {
        onTentative(t, mu, c, beta);
        float pReal;
        if (medium.greyExtinction()) {
            pReal = c.sigmaT.r / mu;
        } else {
            float real = (c.sigmaT * beta).average(), null = (sigmaN * beta).average();
            pReal = real + null > 0 ? real / (real + null) : c.sigmaT.average() / mu;
        }
        bool collided = rng.uniform() < pReal;
        if (!collided && medium.greyExtinction()) return true;  // a null collision of weight 1
        onPiece(start, t, beta);
        start = t;
        if (collided) {
            if (!medium.greyExtinction()) beta *= c.sigmaT * (1 / (mu * pReal));
            flight = {true, t, c};
            return false;
        }
        beta *= sigmaN * (1 / (mu * (1 - pReal)));
        return true;
    });
    if (passed && start < tMax) onPiece(start, tMax, beta);
    if (passed) flight.t = tMax;
    return flight;
}

template <typename OnPiece>
FreeFlight sampleFreeFlight(const Medium& medium, Vec3 o, Vec3 d, float tMax, Rng& rng, Rgb& beta, OnPiece&& onPiece) {
    return sampleFreeFlight(medium, o, d, tMax, rng, beta, onPiece, [](float, float, const MediumCoefficients&, Rgb) {});
}

/// sigma_s / sigma_t per channel (0 where sigma_t is 0).
inline Rgb albedo(const MediumCoefficients& c) {
    auto ratio = [](float s, float t) { return t > 0 ? s / t : 0.0f; };
    return {ratio(c.sigmaS.r, c.sigmaT.r), ratio(c.sigmaS.g, c.sigmaT.g), ratio(c.sigmaS.b, c.sigmaT.b)};
}

/// Ratio tracking: an unbiased estimate of the transmittance over [0, tMax);
/// onTentative(t, mu, c, T) sees every tentative collision with T before it.
template <typename OnTentative>
Rgb ratioTrackingTransmittance(const Medium& medium, Vec3 o, Vec3 d, float tMax, Rng& rng, OnTentative&& onTentative) {
    Rgb T(1);
    bool passed = forEachTentativeCollision(medium, o, d, tMax, rng, [&](float t, float mu, const MediumCoefficients& c, Rgb sigmaN) {
        onTentative(t, mu, c, T);
        T *= sigmaN * (1 / mu);
        float m = T.maxValue();
        if (m >= 0.1f) return true;
        // Russian roulette: survive with probability m.
        if (!(m > 0) || rng.uniform() >= m) return false;
        T *= 1 / m;
        return true;
    });
    return passed ? T : Rgb(0);
}

inline Rgb ratioTrackingTransmittance(const Medium& medium, Vec3 o, Vec3 d, float tMax, Rng& rng) {
    return ratioTrackingTransmittance(medium, o, d, tMax, rng, [](float, float, const MediumCoefficients&, Rgb) {});
}

}  // namespace spbpm
