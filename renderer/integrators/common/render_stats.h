// What a render reports about itself (OUT.json, the progress line, the bench).
#pragma once
#include <cmath>
#include <array>
#include <cstdint>
#include <string>
#include <vector>
#include "parallel/parallel_method.h"
#include "scene/light_component.h"

namespace spbpm {

/// Counts kept per thread and summed; plain numbers, no atomics on the hot path.
struct RayCounts {
    uint64_t backwardPaths = 0;
    uint64_t backwardRays = 0;   // camera, specular-chain, shadow and MIS rays of backward paths
    uint64_t forwardRays = 0;    // forward rays emitted from the lights
    uint64_t forwardSegments = 0;  // rays cast along forward paths
    uint64_t deposits = 0;       // (forward hit, backward photon) connections
    uint64_t causticDeposits = 0;  // those of them that carry caustic light
    uint64_t beamQueries = 0;    // forward-ray pieces in media queried against the volume map
    uint64_t volumeDeposits = 0; // (forward-ray piece, volume photon) connections
    uint64_t rejectedSamples = 0;  // NaN or Inf estimates kept out of the image
    uint64_t sharedProcessings = 0;  // (forward ray, other group's maps) pairs: rays processed against shared maps
    uint64_t closeWaitRays = 0;  // forward rays an owner traced beyond its quota while its maps were held
    uint64_t helpRays = 0;       // forward rays a group done with its phase traced for the others' maps
    uint64_t tracedOn = 0;       // backward paths that went on from their volume photon (phase_mix.h)
    // spbpm-mis: the luminance (summed over pixels and iterations) that the two
    // kinds of technique added beyond the photons' direct light: merges, and the
    // backward paths going on (emitter hits and light samples, path_mis.h).
    double mergedLight = 0, pathLight = 0;

    RayCounts& operator+=(const RayCounts& o) {
        backwardPaths += o.backwardPaths;
        backwardRays += o.backwardRays;
        forwardRays += o.forwardRays;
        forwardSegments += o.forwardSegments;
        deposits += o.deposits;
        causticDeposits += o.causticDeposits;
        beamQueries += o.beamQueries;
        volumeDeposits += o.volumeDeposits;
        rejectedSamples += o.rejectedSamples;
        sharedProcessings += o.sharedProcessings;
        closeWaitRays += o.closeWaitRays;
        helpRays += o.helpRays;
        tracedOn += o.tracedOn;
        mergedLight += o.mergedLight;
        pathLight += o.pathLight;
        return *this;
    }
    uint64_t totalRays() const { return backwardRays + forwardSegments; }
};

/// Wall-clock seconds spent in each step of the method; forward is the tracing of
/// forward rays and deposits the adding of their flux to the map (the forward
/// step's wall time split between the two by the thread time each took). With
/// several synchronous groups each figure is the mean over the groups, and
/// waiting is the time a group spent at synchronizations for the others.
struct TimeSplit {
    double backward = 0, mapBuild = 0, forward = 0, deposits = 0, volumeDeposits = 0, imageForming = 0, waiting = 0;

    TimeSplit& operator+=(const TimeSplit& o) {
        backward += o.backward;
        mapBuild += o.mapBuild;
        forward += o.forward;
        deposits += o.deposits;
        volumeDeposits += o.volumeDeposits;
        imageForming += o.imageForming;
        waiting += o.waiting;
        return *this;
    }
    TimeSplit scaled(double s) const {
        return {backward * s, mapBuild * s, forward * s, deposits * s, volumeDeposits * s, imageForming * s, waiting * s};
    }
    double busy() const { return backward + mapBuild + forward + deposits + volumeDeposits + imageForming; }
};

/// One point of the convergence history, recorded about every second.
struct HistoryPoint {
    double seconds = 0;
    int64_t iterations = 0;
    uint64_t forwardRays = 0, backwardPaths = 0;
    double estimatedError = 0;  // infinite until the estimate exists
    double referenceError = NAN;  // the true error against a reference, when one was given
};

/// Which light components the render computed, of those asked for, and why each
/// the scene can or cannot produce.
struct EffectsRecord {
    Effects requested, active;
    std::array<std::string, kLightComponents> reasons;
};

/// spbpm-mis: what one iteration runs (integrators/spbpm/technique_budget.h):
/// forward rays per pixel (0: the path tracer) and the paths' continuation.
struct TechniqueMix {
    double forwardRaysPerPixel = 0, continuation = 1;
};

struct RenderStats {
    std::string integrator, method, stopReason;
    EffectsRecord effects;
    int threads = 0;
    ParallelLayout layout;
    int64_t iterations = 0;
    double seconds = 0;
    double estimatedError = 0;
    RayCounts counts;
    TimeSplit time;
    std::vector<HistoryPoint> history;
    std::vector<TechniqueMix> budget;  // spbpm-mis: its first and last iterations'
};

}  // namespace spbpm
