#include "output/stats_json.h"
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include "output/atomic_file.h"

namespace spbpm {

namespace {

/// JSON has no infinity: an estimate not yet available is null.
nlohmann::json errorValue(double e) { return std::isfinite(e) ? nlohmann::json(e) : nlohmann::json(); }

}  // namespace

std::string statsToJson(const RenderStats& s, const std::string& scenePath) {
    const RayCounts& c = s.counts;
    nlohmann::json history = nlohmann::json::array();
    for (const HistoryPoint& h : s.history) {
        history.push_back({{"seconds", h.seconds}, {"iterations", h.iterations}, {"forward_rays", h.forwardRays},
                           {"backward_paths", h.backwardPaths}, {"estimated_error", errorValue(h.estimatedError)}});
        if (!std::isnan(h.referenceError)) history.back()["reference_error"] = errorValue(h.referenceError);
    }
    nlohmann::json j = {
        {"scene", scenePath},
        {"integrator", s.integrator},
        {"method", s.method},
        {"threads", s.threads},
        {"parallel", {{"groups", s.layout.groups}, {"map_sharing", s.layout.mapSharing}, {"threads_per_group", s.layout.threadsPerGroup},
                      {"photon_budget", s.layout.photonBudget}, {"shared_processings", c.sharedProcessings},
                      {"close_wait_rays", c.closeWaitRays}, {"help_rays", c.helpRays}}},
        {"seconds", s.seconds},
        {"iterations", s.iterations},
        {"forward_rays", c.forwardRays},
        {"backward_paths", c.backwardPaths},
        {"estimated_error", errorValue(s.estimatedError)},
        {"stop_reason", s.stopReason},
        {"rays", {{"backward", c.backwardRays}, {"forward_segments", c.forwardSegments}, {"total", c.totalRays()}}},
        {"deposits", c.deposits},
        {"beam_queries", c.beamQueries},
        {"volume_deposits", c.volumeDeposits},
        {"rejected_samples", c.rejectedSamples},
        {"time_split", {{"backward", s.time.backward}, {"map_build", s.time.mapBuild},
                        {"forward", s.time.forward}, {"deposits", s.time.deposits},
                        {"volume_deposits", s.time.volumeDeposits}, {"image_forming", s.time.imageForming},
                        {"waiting", s.time.waiting}}},
        {"history", history},
    };
    return j.dump(2) + "\n";
}

void writeStatsJson(const std::string& path, const RenderStats& stats, const std::string& scenePath) {
    std::string text = statsToJson(stats, scenePath);
    writeFileAtomically(path, [&](const std::string& tmp) {
        std::ofstream out(tmp);
        out << text;
        if (!out.flush()) throw std::runtime_error("cannot write '" + path + "'");
    });
}

}  // namespace spbpm
