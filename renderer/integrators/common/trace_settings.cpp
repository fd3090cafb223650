#include "integrators/common/trace_settings.h"
#include <tbb/info.h>
#include <cstdio>
#include <cstdlib>
#include "core/scene_node.h"

namespace spbpm {

void TraceSettings::read(const SceneNode& node) {
    threads = node.getInt("threads", threads, 0, 4096);
    if (node.has("accuracy")) accuracy = node.getNumberIn("accuracy", 0, 1e-6, 10);
    timeLimit = node.getNumberIn("time_limit", timeLimit, 0, 1e9);
    if (node.has("iterations")) iterations = node.getInt("iterations", 1, 1, 2000000000);
    maxDepth = node.getInt("max_depth", maxDepth, 1, 65535);
    if (auto list = node.optionalChild("effects")) {
        if (!list->isSequence() || list->elements().empty())
            list->fail("must be a list of at least one of " + kLightComponentNames.alternatives("and"));
        effects = Effects::none();
        for (const SceneNode& item : list->elements()) {
            auto c = kLightComponentNames.find(item.asString());
            if (!c) item.fail("must be " + kLightComponentNames.alternatives() + ", got '" + item.asString() + "'");
            effects.add(*c);
        }
    }
    seed = uint64_t(node.getInt64("seed", int64_t(seed), 0, int64_t(1) << 53));
    sampler = node.getEnum("sampler", sampler, kPathSamplerNames);
}

std::string TraceSettings::text() const {
    char buf[256];
    std::snprintf(buf, sizeof buf, "threads %d accuracy %.17g time_limit %.17g iterations %lld max_depth %d seed %llu effects %s sampler %s",
                  threads, accuracy.value_or(-1), timeLimit, (long long)iterations.value_or(-1), maxDepth,
                  (unsigned long long)seed, effects.names().c_str(), std::string(kPathSamplerNames.name(sampler)).c_str());
    return buf;
}

int TraceSettings::resolvedThreads() const {
    if (threads > 0) return threads;
    // Inside a Slurm allocation, the CPUs it gave this task: the node's other
    // cores may be another job's.
    if (const char* slurm = std::getenv("SLURM_CPUS_PER_TASK"); slurm && std::atoi(slurm) > 0) return std::atoi(slurm);
    return tbb::info::default_concurrency();
}

}  // namespace spbpm
