#include "output/stats_json.h"

#include <sys/resource.h>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include "output/atomic_file.h"
#include "output/json_number.h"

namespace spbpm {

namespace {

nlohmann::json effectList(Effects e) {
    nlohmann::json list = nlohmann::json::array();
    for (int c = 0; c < kLightComponents; ++c)
        if (e.has(LightComponent(c))) list.push_back(std::string(toString(LightComponent(c))));
    return list;
}

Effects effectsFrom(const nlohmann::json& list) {
    Effects e = Effects::none();
    for (const nlohmann::json& name : list) {
        auto c = kLightComponentNames.find(name.get<std::string>());
        if (!c) throw std::runtime_error("unknown effect " + name.dump());
        e.add(*c);
    }
    return e;
}

nlohmann::json effectsJson(const EffectsRecord& e) {
    nlohmann::json reasons = nlohmann::json::object();
    for (int c = 0; c < kLightComponents; ++c) reasons[std::string(toString(LightComponent(c)))] = e.reasons[size_t(c)];
    return {{"requested", effectList(e.requested)}, {"active", effectList(e.active)}, {"reasons", reasons}};
}

EffectsRecord effectsRecordFrom(const nlohmann::json& j) {
    EffectsRecord e{effectsFrom(j.at("requested")), effectsFrom(j.at("active")), {}};
    for (int c = 0; c < kLightComponents; ++c) e.reasons[size_t(c)] = j.at("reasons").at(std::string(toString(LightComponent(c))));
    return e;
}

/// "paper" or "overlapped", or "none" where every group's maps are its own
/// (read back by kMapSharingOrderNames.find, which finds no "none").
std::string mapSharingName(const ParallelLayout& layout) {
    return layout.mapSharing ? std::string(kMapSharingOrderNames.name(*layout.mapSharing)) : "none";
}

/// The process's largest resident memory so far, in MiB (getrusage; a grid
/// reader's process is its own).
double peakResidentMiB() {
    rusage usage{};
    return getrusage(RUSAGE_SELF, &usage) == 0 ? double(usage.ru_maxrss) / 1024 : 0.0;
}

}  // namespace

RenderStats statsFromJson(const std::string& text) {
    try {
        const nlohmann::json j = nlohmann::json::parse(text);
        RenderStats s;
        s.integrator = j.at("integrator");
        s.method = j.at("method");
        s.threads = j.at("threads");
        s.seconds = j.at("seconds");
        s.iterations = j.at("iterations");
        s.estimatedError = numberOrInfinity(j.at("estimated_error"));
        s.stopReason = j.at("stop_reason");
        s.effects = effectsRecordFrom(j.at("effects"));
        const nlohmann::json &p = j.at("parallel"), &rays = j.at("rays"), &t = j.at("time_split");
        s.layout = {p.at("groups"), p.at("threads_per_group"), p.at("photon_budget"),
                    kMapSharingOrderNames.find(p.at("map_sharing").get<std::string>())};
        RayCounts& c = s.counts;
        c.forwardRays = j.at("forward_rays");
        c.backwardPaths = j.at("backward_paths");
        c.backwardRays = rays.at("backward");
        c.forwardSegments = rays.at("forward_segments");
        c.deposits = j.at("deposits");
        c.causticDeposits = j.at("caustic_deposits");
        c.beamQueries = j.at("beam_queries");
        c.volumeDeposits = j.at("volume_deposits");
        c.rejectedSamples = j.at("rejected_samples");
        c.sharedProcessings = p.at("shared_processings");
        c.closeWaitRays = p.at("close_wait_rays");
        c.helpRays = p.at("help_rays");
        c.tracedOn = j.value("traced_on", uint64_t(0));  // absent from records written before the phase clip
        if (j.contains("techniques")) {  // absent from records written before spbpm-mis
            c.mergedLight = j["techniques"].at("merged_light");
            c.pathLight = j["techniques"].at("path_light");
        }
        s.time = {t.at("backward"), t.at("map_build"), t.at("forward"), t.at("deposits"),
                  t.at("volume_deposits"), t.at("image_forming"), t.at("waiting")};
        for (const nlohmann::json& h : j.at("history")) {
            HistoryPoint point{h.at("seconds"), h.at("iterations"), h.at("forward_rays"), h.at("backward_paths"),
                               numberOrInfinity(h.at("estimated_error"))};
            if (h.contains("reference_error")) point.referenceError = numberOrInfinity(h["reference_error"]);
            s.history.push_back(point);
        }
        return s;
    } catch (const nlohmann::json::exception& e) {
        throw std::runtime_error(std::string("not a render record: ") + e.what());
    }
}

nlohmann::json provenanceJson(const Provenance& p) {
    return {{"spbpm_version", p.version},
            {"spbpm_commit", p.commit},
            {"command_line", p.commandLine},
            {"host", p.host},
            {"started", p.started},
            {"ended", p.ended},
            {"defines", nlohmann::json::parse(definesJson(p))},
            {"files", nlohmann::json::parse(filesJson(p))},
            {"settings", p.settings.empty() ? nlohmann::json(nullptr) : nlohmann::json::parse(p.settings)}};
}

std::string statsToJson(const RenderStats& s, const std::string& scenePath, const Provenance* provenance) {
    const RayCounts& c = s.counts;
    nlohmann::json history = nlohmann::json::array();
    for (const HistoryPoint& h : s.history) {
        history.push_back({{"seconds", h.seconds}, {"iterations", h.iterations}, {"forward_rays", h.forwardRays},
                           {"backward_paths", h.backwardPaths}, {"estimated_error", numberOrNull(h.estimatedError)}});
        if (!std::isnan(h.referenceError)) history.back()["reference_error"] = numberOrNull(h.referenceError);
    }
    nlohmann::json j = {
        {"scene", scenePath},
        {"integrator", s.integrator},
        {"method", s.method},
        {"threads", s.threads},
        {"parallel", {{"groups", s.layout.groups}, {"map_sharing", mapSharingName(s.layout)}, {"threads_per_group", s.layout.threadsPerGroup},
                      {"photon_budget", s.layout.photonBudget}, {"shared_processings", c.sharedProcessings},
                      {"close_wait_rays", c.closeWaitRays}, {"help_rays", c.helpRays}}},
        {"seconds", s.seconds},
        {"iterations", s.iterations},
        {"forward_rays", c.forwardRays},
        {"backward_paths", c.backwardPaths},
        {"estimated_error", numberOrNull(s.estimatedError)},
        {"stop_reason", s.stopReason},
        {"effects", effectsJson(s.effects)},
        {"rays", {{"backward", c.backwardRays}, {"forward_segments", c.forwardSegments}, {"total", c.totalRays()}}},
        {"deposits", c.deposits},
        {"caustic_deposits", c.causticDeposits},
        {"beam_queries", c.beamQueries},
        {"volume_deposits", c.volumeDeposits},
        {"rejected_samples", c.rejectedSamples},
        {"traced_on", c.tracedOn},
        {"techniques", {{"merged_light", c.mergedLight}, {"path_light", c.pathLight},
                        {"merged_share", numberOrNull(c.mergedLight / (c.mergedLight + c.pathLight))}}},
        {"time_split", {{"backward", s.time.backward}, {"map_build", s.time.mapBuild},
                        {"forward", s.time.forward}, {"deposits", s.time.deposits},
                        {"volume_deposits", s.time.volumeDeposits}, {"image_forming", s.time.imageForming},
                        {"waiting", s.time.waiting}}},
        {"history", history},
        {"peak_memory_mib", peakResidentMiB()},
    };
    if (s.budget.size() == 2) {  // spbpm-mis: what the technique budget ran first and last
        auto mix = [](const TechniqueMix& t) {
            return nlohmann::json{{"forward_rays_per_pixel", t.forwardRaysPerPixel}, {"path_continuation", t.continuation}};
        };
        j["techniques"]["first_iteration"] = mix(s.budget[0]);
        j["techniques"]["last_iteration"] = mix(s.budget[1]);
    }
    if (provenance) j["provenance"] = provenanceJson(*provenance);
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

void writeStatsJson(const std::string& path, const RenderStats& stats, const Provenance& provenance) {
    writeTextFileAtomically(path, statsToJson(stats, provenance.scene, &provenance));
}

}  // namespace spbpm
