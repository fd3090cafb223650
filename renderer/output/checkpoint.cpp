#include "output/checkpoint.h"
#include "core/hash.h"
#include <cstring>
#include <filesystem>
#include <sstream>
#include "output/atomic_file.h"
#include "film/film_state.h"
#include "output/stats_json.h"

namespace spbpm {

namespace {

constexpr const char* kMagic = "spbpm-checkpoint 2\n";

std::string readWholeFile(const std::string& path) {
    auto text = readFileText(path);
    if (!text) throw CheckpointError("cannot read '" + path + "'");
    return *text;
}

}  // namespace

std::string estimatorFingerprint(const std::string& sceneFile, int width, int height, const RenderSettings& s) {
    const std::string scene = readWholeFile(sceneFile);
    char head[192], tail[128];
    std::snprintf(head, sizeof head, "scene %016llx film %dx%d integrator %s seed %llu max_depth %d ",
                  (unsigned long long)fnv1a(scene), width, height, std::string(kIntegratorNames.name(s.integrator)).c_str(),
                  (unsigned long long)s.seed, s.maxDepth);
    std::snprintf(tail, sizeof tail, " effects %s slice %lld/%lld", s.effects.names().c_str(), (long long)s.slice.task,
                  (long long)s.slice.tasks);
    return head + s.spbpm.estimatorText() + tail;
}

void writeCheckpoint(const std::string& path, const std::string& fingerprint, const RenderStats& stats,
                     const FilmAccumulator& film) {
    std::ostringstream body;
    const std::string json = statsToJson(stats, "");
    const uint64_t jsonSize = json.size();
    body << kMagic << fingerprint << '\n';
    body.write(reinterpret_cast<const char*>(&jsonSize), sizeof jsonSize);
    body << json;
    writeFilmState(body, film);
    std::string bytes = body.str();
    const uint64_t sum = fnv1a(bytes);
    bytes.append(reinterpret_cast<const char*>(&sum), sizeof sum);
    writeTextFileAtomically(path, bytes);
}

std::optional<RenderStats> readCheckpoint(const std::string& path, const std::string& fingerprint,
                                          FilmAccumulator& film) {
    if (!std::filesystem::exists(path)) return std::nullopt;
    const std::string bytes = readWholeFile(path);
    const std::string head = std::string(kMagic) + fingerprint + "\n";
    uint64_t sum = 0;
    if (bytes.size() < head.size() + 2 * sizeof(uint64_t) || bytes.compare(0, std::strlen(kMagic), kMagic) != 0)
        throw CheckpointError("'" + path + "' is not an spbpm checkpoint");
    std::memcpy(&sum, bytes.data() + bytes.size() - sizeof sum, sizeof sum);
    if (sum != fnv1a(std::string_view(bytes).substr(0, bytes.size() - sizeof sum)))
        throw CheckpointError("checkpoint '" + path + "' is corrupt (its checksum does not match)");
    if (bytes.compare(0, head.size(), head) != 0)
        throw CheckpointError("checkpoint '" + path + "' was rendered from another scene file or estimator settings");
    std::istringstream in(bytes.substr(head.size(), bytes.size() - head.size() - sizeof sum));
    uint64_t jsonSize = 0;
    in.read(reinterpret_cast<char*>(&jsonSize), sizeof jsonSize);
    if (!in || jsonSize > bytes.size()) throw CheckpointError("checkpoint '" + path + "' is cut short");
    std::string json(jsonSize, '\0');
    if (!in.read(json.data(), std::streamsize(jsonSize))) throw CheckpointError("checkpoint '" + path + "' is cut short");
    try {
        RenderStats stats = statsFromJson(json);
        readFilmState(in, film);  // the film unchanged if it throws
        return stats;
    } catch (const std::runtime_error& e) {
        throw CheckpointError("checkpoint '" + path + "': " + e.what());
    }
}

}  // namespace spbpm
