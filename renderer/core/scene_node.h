// A mapping of a scene description (core/scene_value.h), read the way a scene
// object validates itself: each typed getter checks type and range, remembers the
// key as used, and every error names file, line, column and the key's full path.
// Once an object has read what it knows, finish() rejects any key it did not read.
#pragma once
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>
#include "core/enum_names.h"
#include "core/rgb.h"
#include "core/transform.h"
#include "core/vector.h"
#include "core/scene_error.h"
#include "core/scene_value.h"

namespace spbpm {

class SceneNode {
public:
    /// Parses a whole YAML file; syntax errors become SceneErrors with their position.
    static SceneNode loadFile(const std::string& path);
    static SceneNode parse(const std::string& text, const std::string& fileName);

    /// The root of a tree read from any file.
    explicit SceneNode(SceneValue root);

    const std::string& file() const;
    const std::string& path() const { return path_; }
    SourceLocation location() const;
    /// The folder of the scene file, for resolving relative paths ("" for the cwd).
    std::string directory() const;
    /// A file the scene names, relative to its folder; the path is recorded
    /// among the tree's files (files()).
    std::string resolvePath(const std::string& relative) const;
    /// Files read to make this tree that it does not name (a Mitsuba scene's
    /// includes and spectra): recorded among its files.
    void recordFiles(const std::vector<std::string>& paths) const;
    /// Every file this tree was read from, then every file recorded or given a
    /// path by resolvePath, each once (as an absolute path), in the order met.
    std::vector<std::string> files() const;

    bool isMap() const { return value_->kind == SceneValue::Kind::Map; }
    bool isNull() const { return value_->kind == SceneValue::Kind::Null; }
    bool isSequence() const { return value_->kind == SceneValue::Kind::List; }
    bool isScalar() const { return value_->kind == SceneValue::Kind::Scalar; }
    bool has(const std::string& key) const;

    /// The value under key, which must exist; marks it used.
    SceneNode child(const std::string& key) const;
    std::optional<SceneNode> optionalChild(const std::string& key) const;
    /// The elements of a sequence.
    std::vector<SceneNode> elements() const;
    /// The (key, value) pairs of a mapping, in file order, all marked used.
    std::vector<std::pair<std::string, SceneNode>> entries() const;

    // Typed values of this node itself.
    std::string asString() const;
    double asNumber() const;
    bool asBool() const;
    Vec3 asVec3() const;
    /// A colour: [r, g, b] or a single number v meaning [v, v, v].
    Rgb asRgb() const;
    /// A colour whose every component lies in [lo, hi].
    Rgb asRgbIn(float lo, float hi) const;
    Transform asTransform() const;

    // Typed values under a key, with a default when absent.
    std::string getString(const std::string& key) const;
    std::string getString(const std::string& key, const std::string& fallback) const;
    double getNumber(const std::string& key) const;
    double getNumber(const std::string& key, double fallback) const;
    /// A number that must lie in [lo, hi]; open ends via the bounds' own meaning.
    double getNumberIn(const std::string& key, double fallback, double lo, double hi) const;
    int getInt(const std::string& key, int fallback, int lo, int hi) const;
    int64_t getInt64(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) const;
    bool getBool(const std::string& key, bool fallback) const;
    Vec3 getVec3(const std::string& key) const;
    Vec3 getVec3(const std::string& key, Vec3 fallback) const;
    Rgb getRgb(const std::string& key) const;
    Rgb getRgb(const std::string& key, Rgb fallback) const;
    /// A colour whose components must lie in [lo, hi].
    Rgb getRgbIn(const std::string& key, Rgb fallback, float lo, float hi) const;
    Transform getTransform(const std::string& key) const;  // identity when absent
    /// One of the names of an enum's table.
    template <typename E, size_t N>
    E getEnum(const std::string& key, E fallback, const EnumNames<E, N>& names) const {
        auto c = optionalChild(key);
        if (!c) return fallback;
        const std::string name = c->asString();
        if (auto value = names.find(name)) return *value;
        c->fail("must be " + names.alternatives() + ", got '" + name + "'");
    }

    /// Rejects every key of this mapping that no getter has read.
    void finish() const;
    /// Rejects, up front, every key of this mapping that is not one of `known`.
    void allowOnly(std::initializer_list<std::string> known) const;
    /// Throws a SceneError at this node (or at its key, when given).
    [[noreturn]] void fail(const std::string& reason) const;
    [[noreturn]] void failAt(const std::string& key, const std::string& reason) const;

private:
    SceneNode(std::shared_ptr<const SceneValue> root, const SceneValue* value, std::string path,
              std::shared_ptr<std::vector<std::string>> named);
    SceneNode at(const SceneValue& value, std::string path) const;
    std::string childPath(const std::string& key) const;
    void requireMap() const;
    [[noreturn]] void failUnknownKey(const SceneEntry& entry) const;

    std::shared_ptr<const SceneValue> root_;  // keeps the tree alive
    const SceneValue* value_;
    std::string path_;
    std::shared_ptr<std::set<std::string>> used_ = std::make_shared<std::set<std::string>>();
    std::shared_ptr<std::vector<std::string>> named_;  // resolvePath's and recordFiles', shared by the whole tree
};

}  // namespace spbpm
