#include "output/provenance.h"
#include <openssl/evp.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include "core/build_info.h"

namespace spbpm {
namespace {

std::string shellQuoted(const std::string& arg) {
    if (!arg.empty() && arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=:,+@%") == std::string::npos)
        return arg;
    std::string quoted = "'";
    for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

template <typename T>
nlohmann::json orNull(const std::optional<T>& value) {
    return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

}  // namespace

std::string hostName() {
    char name[256] = {};
    return ::gethostname(name, sizeof name - 1) == 0 ? name : "unknown";
}

std::string processCommandLine() {
    std::ifstream in("/proc/self/cmdline", std::ios::binary);
    std::string line, arg;
    while (std::getline(in, arg, '\0')) line += (line.empty() ? "" : " ") + shellQuoted(arg);
    return line;
}

std::string sha256OfFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read '" + path + "' to hash it");
    const std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> context(EVP_MD_CTX_new(), EVP_MD_CTX_free);
    if (!context || EVP_DigestInit_ex(context.get(), EVP_sha256(), nullptr) != 1)
        throw std::runtime_error("cannot hash '" + path + "': OpenSSL's SHA-256 is not available");
    std::vector<char> chunk(1 << 20);
    while (in.read(chunk.data(), std::streamsize(chunk.size())) || in.gcount() > 0)
        EVP_DigestUpdate(context.get(), chunk.data(), size_t(in.gcount()));
    if (in.bad()) throw std::runtime_error("cannot read '" + path + "' to hash it");
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int length = 0;
    EVP_DigestFinal_ex(context.get(), digest, &length);
    static constexpr char kHex[] = "0123456789abcdef";
    std::string hex;
    for (unsigned int i = 0; i < length; ++i) hex += {kHex[digest[i] >> 4], kHex[digest[i] & 15]};
    return hex;
}

std::string filesJson(const Provenance& p) {
    nlohmann::json files = nlohmann::json::array();
    for (const SourceFile& f : p.files)
        files.push_back({{"path", f.path}, {"sha256", f.sha256.empty() ? nlohmann::json(nullptr) : nlohmann::json(f.sha256)},
                         {"bytes", f.bytes}});
    return files.dump();
}

std::string definesJson(const Provenance& p) { return nlohmann::json(p.defines).dump(); }

std::string settingsJson(const RenderSettings& s, int indent) {
    std::vector<std::string> effects;
    for (int c = 0; c < kLightComponents; ++c)
        if (s.effects.has(LightComponent(c))) effects.emplace_back(toString(LightComponent(c)));
    const SpbpmSettings& p = s.spbpm;
    const nlohmann::json j = {
        {"integrator", std::string(kIntegratorNames.name(s.integrator))},
        {"time_limit", s.timeLimit},
        {"accuracy", orNull(s.accuracy)},
        {"iterations", orNull(s.iterations)},
        {"threads", s.threads},
        {"seed", s.seed},
        {"sampler", std::string(kPathSamplerNames.name(s.sampler))},
        {"max_depth", s.maxDepth},
        {"effects", effects},
        {"method", std::string(kParallelMethodNames.name(p.method))},
        {"groups", p.groups},
        {"map_sharing", std::string(kMapSharingOrderNames.name(p.mapSharing))},
        {"photon_budget", p.photonBudget},
        {"forward_rays_per_pixel", p.forwardRaysPerPixel},
        {"alpha", p.alpha},
        {"initial_radius", p.initialRadiusPixels},
        {"kernel_edges", p.kernelEdges},
        {"phase_clip", p.phaseClip},
        {"phase_clip_merge", p.phaseClipMerge ? nlohmann::json(*p.phaseClipMerge) : nlohmann::json("auto")},
        {"path_continuation", p.pathContinuation},
        {"technique_budget", std::string(kTechniqueBudgetNames.name(p.techniqueBudget))},
    };
    return j.dump(indent);
}

Provenance provenanceOf(const Scene& scene, const std::string& scenePath, const SceneDefines& defines,
                        const RenderSettings& settings, const std::string& started) {
    Provenance p{spbpmVersion(), spbpmCommit(), processCommandLine(), hostName(), started, "", scenePath, defines, {},
                 settingsJson(settings)};
    for (const std::string& file : scene.files) {
        SourceFile& f = p.files.emplace_back(SourceFile{file, "", 0});
        std::error_code ec;
        if (const auto bytes = std::filesystem::file_size(file, ec); !ec) f.bytes = bytes;
        try {
            f.sha256 = sha256OfFile(file);
        } catch (const std::runtime_error&) {  // a scene made from text (tests), or a file gone since
        }
    }
    return p;
}

namespace {

/// A JSON value of the record's settings as a scene value: scalars as their
/// text, lists item by item; null (a setting not set) is left out by the caller.
SceneValue settingValue(const nlohmann::json& value, const SourcePosition& here) {
    if (value.is_array()) {
        SceneValue list = SceneValue::list(here);
        for (const nlohmann::json& item : value) list.items.push_back(settingValue(item, here));
        return list;
    }
    return SceneValue::scalar(value.is_string() ? value.get<std::string>() : value.dump(), here);
}

}  // namespace

Replay readReplay(const std::string& jsonPath) {
    std::ifstream in(jsonPath);
    if (!in) throw std::runtime_error("--replay '" + jsonPath + "': cannot open the file");
    nlohmann::json record;
    try {
        record = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        throw std::runtime_error("--replay '" + jsonPath + "': not JSON: " + e.what());
    }
    auto fail = [&](const std::string& key, const std::string& why) -> std::runtime_error {
        return std::runtime_error("--replay '" + jsonPath + "': " + key + ": " + why);
    };
    if (!record.is_object() || !record.contains("provenance") || !record["provenance"].is_object())
        throw fail("provenance", "the record has none (written by an spbpm before provenance, or not a render's)");
    const nlohmann::json& p = record["provenance"];
    if (!p.contains("settings") || !p["settings"].is_object()) throw fail("provenance.settings", "missing: nothing to render with");
    try {
        const auto files = p.at("files");
        for (size_t i = 0; i < files.size(); ++i) {
            const std::string path = files[i].at("path"), key = "provenance.files[" + std::to_string(i) + "]";
            if (files[i].at("sha256").is_null()) throw fail(key, "'" + path + "' could not be read when it was rendered");
            std::string now;
            try {
                now = sha256OfFile(path);
            } catch (const std::runtime_error&) {
                throw fail(key, "'" + path + "' is gone (or cannot be read)");
            }
            if (now != files[i]["sha256"].get<std::string>())
                throw fail(key, "'" + path + "' has changed since the render (SHA-256 " + files[i]["sha256"].get<std::string>() +
                                    ", now " + now + ")");
        }
        if (files.empty()) throw fail("provenance.files", "empty: the record names no scene file");
        Replay replay{files[0].at("path"), {}, SceneNode(SceneValue())};
        const nlohmann::json defines = p.value("defines", nlohmann::json::object());
        for (const auto& [name, value] : defines.items()) replay.defines[name] = value;
        const SourcePosition here{std::make_shared<const std::string>(jsonPath)};
        SceneValue layer = SceneValue::map(here);
        for (const auto& [key, value] : p.at("settings").items())
            if (!value.is_null()) layer.add(key, settingValue(value, here));
        replay.settings = SceneNode(std::move(layer));
        return replay;
    } catch (const nlohmann::json::exception& e) {
        throw fail("provenance", std::string("not as spbpm writes it: ") + e.what());
    }
}

}  // namespace spbpm
