// A Mitsuba 3 scene's objects (xml_document.h) turned into spbpm's own scene
// description, the tree that a YAML scene file gives, so that one loader builds
// and validates every scene. Each plugin is read with Mitsuba's parameter names,
// defaults and conventions; a plugin or a parameter spbpm does not render is an
// error naming it, never dropped. The values keep their XML positions and are
// labelled with their Mitsuba names, so that a later range error reads
// "scene.xml:12:9: <bsdf type="diffuse">.reflectance: ...".
#pragma once
#include "core/scene_value.h"
#include "scene/mitsuba/xml_document.h"

namespace spbpm::mitsuba {

/// The scene in spbpm's keys (docs/scene-format.md), from the document's <scene>.
SceneValue translate(const Object& scene);

}  // namespace spbpm::mitsuba
