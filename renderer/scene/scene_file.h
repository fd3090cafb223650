// A scene file read into spbpm's scene description, whichever format it is in:
// Mitsuba 3 XML for `.xml`, spbpm's YAML for any other name.
#pragma once
#include <map>
#include <string>
#include "core/scene_node.h"

namespace spbpm {

/// `-D name=value`: the values of an XML scene's `$name`s, over its <default>s.
using SceneDefines = std::map<std::string, std::string>;

bool isMitsubaScene(const std::string& path);
/// The description Scene::build reads; throws SceneError naming file, line and key
/// (or element). Defines are an error for a YAML scene, which has no `$name`s.
SceneNode readSceneFile(const std::string& path, const SceneDefines& defines = {});
/// The same from text (tests); fileName decides the format and where relative paths start.
SceneNode parseSceneText(const std::string& text, const std::string& fileName, const SceneDefines& defines = {});

}  // namespace spbpm
