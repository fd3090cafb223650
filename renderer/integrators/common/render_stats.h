// What a render reports about itself (OUT.json, the progress line, the bench).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace spbpm {

/// Counts kept per thread and summed; plain integers, no atomics on the hot path.
struct RayCounts {
    uint64_t backwardPaths = 0;
    uint64_t backwardRays = 0;   // camera, specular-chain, shadow and MIS rays of backward paths
    uint64_t forwardRays = 0;    // forward rays emitted from the lights
    uint64_t forwardSegments = 0;  // rays cast along forward paths
    uint64_t deposits = 0;       // (forward hit, backward photon) connections
    uint64_t beamQueries = 0;    // forward-ray pieces in media queried against the volume map
    uint64_t volumeDeposits = 0; // (forward-ray piece, volume photon) connections
    uint64_t rejectedSamples = 0;  // NaN or Inf estimates kept out of the image

    RayCounts& operator+=(const RayCounts& o) {
        backwardPaths += o.backwardPaths;
        backwardRays += o.backwardRays;
        forwardRays += o.forwardRays;
        forwardSegments += o.forwardSegments;
        deposits += o.deposits;
        beamQueries += o.beamQueries;
        volumeDeposits += o.volumeDeposits;
        rejectedSamples += o.rejectedSamples;
        return *this;
    }
    uint64_t totalRays() const { return backwardRays + forwardSegments; }
};

/// Wall-clock seconds spent in each step of the method; forward is the tracing of
/// forward rays and deposits the adding of their flux to the map (the forward
/// step's wall time split between the two by the thread time each took).
struct TimeSplit {
    double backward = 0, mapBuild = 0, forward = 0, deposits = 0, volumeDeposits = 0, imageForming = 0;
};

/// One point of the convergence history, recorded about every second.
struct HistoryPoint {
    double seconds = 0;
    int64_t iterations = 0;
    uint64_t forwardRays = 0, backwardPaths = 0;
    double estimatedError = 0;  // infinite until the estimate exists
};

struct RenderStats {
    std::string integrator, method, stopReason;
    int threads = 0;
    int64_t iterations = 0;
    double seconds = 0;
    double estimatedError = 0;
    RayCounts counts;
    TimeSplit time;
    std::vector<HistoryPoint> history;
};

}  // namespace spbpm
