#include "scene/render_settings.h"
#include <cstdlib>
#include <tbb/info.h>
#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include "scene/scene_node.h"

namespace spbpm {

void RenderSettings::read(const SceneNode& node) {
    integrator = node.getString("integrator", integrator);
    if (integrator != "spbpm" && integrator != "pt") node.failAt("integrator", "must be spbpm or pt, got '" + integrator + "'");
    method = node.getString("method", method);
    if (method != "sync" && method != "async" && method != "semisync")
        node.failAt("method", "must be sync, async or semisync, got '" + method + "'");
    threads = node.getInt("threads", threads, 0, 4096);
    groups = node.getInt("groups", groups, 0, 1024);
    mapSharing = node.getString("map_sharing", mapSharing);
    if (mapSharing != "paper" && mapSharing != "overlapped")
        node.failAt("map_sharing", "must be paper or overlapped, got '" + mapSharing + "'");
    photonBudget = uint64_t(node.getInt64("photon_budget", int64_t(photonBudget), 0, int64_t(1) << 40));
    if (node.has("accuracy")) accuracy = node.getNumberIn("accuracy", 0, 1e-6, 10);
    timeLimit = node.getNumberIn("time_limit", timeLimit, 0, 1e9);
    if (node.has("iterations")) iterations = node.getInt("iterations", 1, 1, 2000000000);
    maxDepth = node.getInt("max_depth", maxDepth, 1, 65535);
    if (auto list = node.optionalChild("effects")) {
        if (!list->isSequence() || list->elements().empty())
            list->fail("must be a list of at least one of direct, indirect, caustics and volume");
        effects = Effects::none();
        for (const SceneNode& item : list->elements()) {
            auto c = lightComponentNamed(item.asString());
            if (!c) item.fail("must be direct, indirect, caustics or volume, got '" + item.asString() + "'");
            effects.add(*c);
        }
    }
    seed = uint64_t(node.getInt64("seed", int64_t(seed), 0, int64_t(1) << 53));
    forwardRaysPerPixel = node.getNumberIn("forward_rays_per_pixel", forwardRaysPerPixel, 1e-3, 1e4);
    alpha = node.getNumberIn("alpha", alpha, 0.01, 0.99);
    initialRadiusPixels = node.getNumberIn("initial_radius", initialRadiusPixels, 1e-3, 1e3);
    edgeProbes = node.getInt("edge_probes", edgeProbes, 0, 64);
    node.finish();
}

Effects RenderSettings::parseEffects(const std::string& commaList) {
    Effects e = Effects::none();
    size_t start = 0;
    while (start <= commaList.size()) {
        const size_t end = std::min(commaList.find(',', start), commaList.size());
        const std::string name = commaList.substr(start, end - start);
        auto c = lightComponentNamed(name);
        if (!c) throw std::runtime_error("--effects: must be a comma-separated list of direct, indirect, caustics and volume, got '" + name + "'");
        e.add(*c);
        start = end + 1;
    }
    return e;
}

std::string RenderSettings::text() const {
    char buf[768];
    std::snprintf(buf, sizeof buf,
                  "integrator %s method %s threads %d groups %d map_sharing %s photon_budget %llu accuracy %.17g "
                  "time_limit %.17g iterations %lld max_depth %d seed %llu effects %s forward_rays_per_pixel %.17g "
                  "alpha %.17g initial_radius %.17g edge_probes %d",
                  integrator.c_str(), method.c_str(), threads, groups, mapSharing.c_str(),
                  (unsigned long long)photonBudget, accuracy.value_or(-1), timeLimit, (long long)iterations.value_or(-1),
                  maxDepth, (unsigned long long)seed, effects.names().c_str(), forwardRaysPerPixel, alpha,
                  initialRadiusPixels, edgeProbes);
    return buf;
}

int RenderSettings::resolvedThreads() const {
    if (threads > 0) return threads;
    // Inside a Slurm allocation, the CPUs it gave this task: the node's other
    // cores may be another job's.
    if (const char* slurm = std::getenv("SLURM_CPUS_PER_TASK"); slurm && std::atoi(slurm) > 0) return std::atoi(slurm);
    return tbb::info::default_concurrency();
}

}  // namespace spbpm
