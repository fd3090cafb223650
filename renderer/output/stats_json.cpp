#include "output/stats_json.h"
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include "output/atomic_file.h"

namespace spbpm {

std::string statsToJson(const RenderStats& s, const std::string& scenePath) {
    const RayCounts& c = s.counts;
    nlohmann::json j = {
        {"scene", scenePath},
        {"integrator", s.integrator},
        {"method", s.method},
        {"threads", s.threads},
        {"seconds", s.seconds},
        {"iterations", s.iterations},
        {"forward_rays", c.forwardRays},
        {"backward_paths", c.backwardPaths},
        // JSON has no infinity: an estimate not yet available is null
        {"estimated_error", std::isfinite(s.estimatedError) ? nlohmann::json(s.estimatedError) : nlohmann::json()},
        {"stop_reason", s.stopReason},
        {"rays", {{"backward", c.backwardRays}, {"forward_segments", c.forwardSegments}, {"total", c.totalRays()}}},
        {"deposits", c.deposits},
        {"rejected_samples", c.rejectedSamples},
        {"time_split", {{"backward", s.time.backward}, {"map_build", s.time.mapBuild},
                        {"forward", s.time.forward}, {"deposits", s.time.deposits},
                        {"image_forming", s.time.imageForming}}},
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
