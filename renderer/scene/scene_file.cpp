#include "scene/scene_file.h"
#include <filesystem>
#include "scene/mitsuba/translate.h"

namespace spbpm {

bool isMitsubaScene(const std::string& path) { return std::filesystem::path(path).extension() == ".xml"; }

namespace {

void requireNoDefines(const std::string& path, const SceneDefines& defines) {
    if (!defines.empty())
        throw SceneError({path, 0, 0}, "-D " + defines.begin()->first,
                         "defines fill a Mitsuba XML scene's $names; this is a YAML scene");
}

}  // namespace

SceneNode readSceneFile(const std::string& path, const SceneDefines& defines) {
    if (isMitsubaScene(path)) {
        const mitsuba::Object document = mitsuba::readDocument(path, defines);
        SceneNode root(mitsuba::translate(document));
        root.recordFiles(document.filesRead);
        return root;
    }
    requireNoDefines(path, defines);
    return SceneNode::loadFile(path);
}

SceneNode parseSceneText(const std::string& text, const std::string& fileName, const SceneDefines& defines) {
    if (isMitsubaScene(fileName)) return SceneNode(mitsuba::translate(mitsuba::parseDocument(text, fileName, defines)));
    requireNoDefines(fileName, defines);
    return SceneNode::parse(text, fileName);
}

}  // namespace spbpm
