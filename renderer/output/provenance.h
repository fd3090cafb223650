// What made a render, written into OUT.json ("provenance") and the EXR's
// header: this spbpm (version and commit), the command that ran, the machine,
// when, the scene's files with their SHA-256, and every setting in effect after
// all the layers (scene, queue defaults, job, command line).
#pragma once
#include <string>
#include <vector>
#include "core/scene_node.h"
#include "integrators/render_settings.h"
#include "output/timestamp.h"
#include "scene/scene.h"

namespace spbpm {

struct SourceFile {
    std::string path;
    std::string sha256;  // lowercase hex; empty when the file could not be read
    uint64_t bytes = 0;
};

struct Provenance {
    std::string version, commit;  // core/build_info.h
    std::string commandLine;      // the process's arguments, shell-quoted
    std::string host;
    std::string started, ended;   // UTC, ISO 8601 ("2026-12-25T04:56:07Z"); ended: when the outputs were written
    std::string scene;            // the scene file, as given
    SceneDefines defines;         // an XML scene's $NAMEs
    std::vector<SourceFile> files;  // Scene::files (absolute paths), hashed
    std::string settings;         // the effective settings, a JSON object (settingsJson; phase_clip_merge "auto" when not set)
};

/// The provenance of a render of scene (read from scenePath with defines)
/// with settings, begun at `started`: the files are hashed now.
Provenance provenanceOf(const Scene& scene, const std::string& scenePath, const SceneDefines& defines,
                        const RenderSettings& settings, const std::string& started);

/// What `spbpm render --replay OUT.json` renders again: the scene (its first
/// file's absolute path), its defines, and the settings the record holds, as a
/// settings layer.
struct Replay {
    std::string scene;
    SceneDefines defines;
    SceneNode settings;
};
/// Reads the provenance of the record at jsonPath and checks that every file it
/// names still has its SHA-256; throws std::runtime_error naming the record,
/// the key and the file that differs, or a record without a provenance.
Replay readReplay(const std::string& jsonPath);

/// This machine's host name ("unknown" when it cannot be had).
std::string hostName();
/// This process's command line (/proc/self/cmdline), each argument shell-quoted where it needs it.
std::string processCommandLine();
/// The SHA-256 of a file's bytes, in hex; throws std::runtime_error naming it when it cannot be read.
std::string sha256OfFile(const std::string& path);
/// The provenance's files and defines as JSON text (OUT.json's, the EXR header's).
std::string filesJson(const Provenance& provenance);
std::string definesJson(const Provenance& provenance);
/// Every render setting by its key, as the scene-format docs name them: a JSON
/// object, on one line or indented by `indent` spaces.
std::string settingsJson(const RenderSettings& settings, int indent = -1);

}  // namespace spbpm
