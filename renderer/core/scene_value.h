// A scene description as a tree, the same whatever file it was read from (a YAML
// scene, a queue, the command line's settings, or a Mitsuba XML scene turned into
// spbpm's keys): nothing, a scalar's text, a list, or a mapping in file order.
// Every value and every key knows where it was written, so that SceneNode's
// errors name the file, line and column of the text the user wrote.
#pragma once
#include <memory>
#include <string>
#include <vector>
#include "core/scene_error.h"

namespace spbpm {

struct SceneEntry;

/// Where a value or key was written: the file (shared by the whole file's tree), line, column.
struct SourcePosition {
    std::shared_ptr<const std::string> file;
    int line = 0, column = 0;  // 1-based; 0 when unknown

    SourceLocation location() const { return {file ? *file : std::string(), line, column}; }
};

struct SceneValue {
    enum class Kind { Null, Scalar, List, Map };

    Kind kind = Kind::Null;
    std::string text;                // a scalar's text, as written
    std::vector<SceneValue> items;   // a list's elements
    std::vector<SceneEntry> entries; // a mapping's keys and values, in file order
    SourcePosition where;
    /// Names the value in messages instead of its key path when not empty (a
    /// translated file's own words for it, such as `<bsdf id="white">`).
    std::string label;

    static SceneValue scalar(std::string text, SourcePosition where);
    static SceneValue list(SourcePosition where);
    static SceneValue map(SourcePosition where);

    /// The first entry under key, or nullptr.
    const SceneValue* find(const std::string& key) const;
    /// Appends an entry to a mapping (at the value's own position) and returns its value.
    SceneValue& add(const std::string& key, SceneValue value);
};

struct SceneEntry {
    std::string key;
    SourcePosition where;
    SceneValue value;
};

}  // namespace spbpm
