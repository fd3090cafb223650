// The one error type of scene loading: it always names the file, the position in
// it and the key, e.g. "scene.yaml:12:5: materials.white.reflectance: must lie in [0, 1]".
#pragma once
#include <stdexcept>
#include <string>

namespace spbpm {

struct SourceLocation {
    std::string file;
    int line = 0, column = 0;  // 1-based; 0 when unknown
};

class SceneError : public std::runtime_error {
public:
    SceneError(const SourceLocation& where, const std::string& key, const std::string& reason)
        : std::runtime_error(format(where, key, reason)), where_(where), key_(key), reason_(reason) {}

    /// Its parts, for callers that show them apart (the Python module's exception).
    const SourceLocation& where() const { return where_; }
    const std::string& key() const { return key_; }
    const std::string& reason() const { return reason_; }

private:
    static std::string format(const SourceLocation& where, const std::string& key, const std::string& reason) {
        std::string s = where.file;
        if (where.line > 0) s += ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
        s += ": ";
        if (!key.empty()) s += key + ": ";
        return s + reason;
    }

    SourceLocation where_;
    std::string key_, reason_;
};

}  // namespace spbpm
