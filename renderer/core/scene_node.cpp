#include "core/scene_node.h"
#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>

namespace spbpm {
namespace {

SourcePosition positionOf(const YAML::Mark& mark, const std::shared_ptr<const std::string>& file) {
    if (mark.is_null()) return {file, 0, 0};
    return {file, mark.line + 1, mark.column + 1};
}

/// The YAML document as a scene description, every value and key with its position.
SceneValue fromYaml(const YAML::Node& n, const std::shared_ptr<const std::string>& file) {
    const SourcePosition where = positionOf(n.Mark(), file);
    switch (n.Type()) {
        case YAML::NodeType::Scalar: return SceneValue::scalar(n.Scalar(), where);
        case YAML::NodeType::Sequence: {
            SceneValue list = SceneValue::list(where);
            for (const YAML::Node& e : n) list.items.push_back(fromYaml(e, file));
            return list;
        }
        case YAML::NodeType::Map: {
            SceneValue map = SceneValue::map(where);
            for (auto it = n.begin(); it != n.end(); ++it)
                map.entries.push_back({it->first.Scalar(), positionOf(it->first.Mark(), file), fromYaml(it->second, file)});
            return map;
        }
        default: {
            SceneValue null;
            null.where = where;
            return null;
        }
    }
}

std::string describe(const SceneValue& v) {
    switch (v.kind) {
        case SceneValue::Kind::Map: return "a mapping";
        case SceneValue::Kind::List: return "a list";
        case SceneValue::Kind::Null: return "nothing";
        case SceneValue::Kind::Scalar: return "'" + v.text + "'";
    }
    return "an undefined value";
}

/// Fails at node unless lo <= v <= hi; `what` names the value ("" or "each component ").
void requireRange(const SceneNode& node, double v, double lo, double hi, const char* what) {
    if (v >= lo && v <= hi) return;
    std::ostringstream s;
    s << what << "must lie in [" << lo << ", " << hi << "], got " << v;
    node.fail(s.str());
}

}  // namespace

SceneNode SceneNode::loadFile(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw SceneError({path, 0, 0}, "", "cannot open the file");
    std::stringstream text;
    text << in.rdbuf();
    return parse(text.str(), path);
}

SceneNode SceneNode::parse(const std::string& text, const std::string& fileName) {
    auto file = std::make_shared<const std::string>(fileName);
    YAML::Node root;
    try {
        root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
        throw SceneError(positionOf(e.mark, file).location(), "", "YAML syntax: " + e.msg);
    }
    SceneNode node(fromYaml(root, file));
    if (!node.isMap()) node.fail("the file must be a YAML mapping at the top level");
    return node;
}

SceneNode::SceneNode(SceneValue root)
    : root_(std::make_shared<const SceneValue>(std::move(root))),
      value_(root_.get()),
      path_(root_->label),
      named_(std::make_shared<std::vector<std::string>>()) {}

SceneNode::SceneNode(std::shared_ptr<const SceneValue> root, const SceneValue* value, std::string path,
                     std::shared_ptr<std::vector<std::string>> named)
    : root_(std::move(root)), value_(value), path_(std::move(path)), named_(std::move(named)) {}

/// A node for a value of this tree; a labelled value is named by its label.
SceneNode SceneNode::at(const SceneValue& value, std::string path) const {
    return SceneNode(root_, &value, value.label.empty() ? std::move(path) : value.label, named_);
}

const std::string& SceneNode::file() const {
    static const std::string none;
    return value_->where.file ? *value_->where.file : none;
}

SourceLocation SceneNode::location() const { return value_->where.location(); }

std::string SceneNode::directory() const { return std::filesystem::path(file()).parent_path().string(); }

std::string SceneNode::resolvePath(const std::string& relative) const {
    const std::filesystem::path p(relative);
    const std::string path = p.is_absolute() ? p.string() : (std::filesystem::path(directory()) / p).lexically_normal().string();
    recordFiles({path});
    return path;
}

void SceneNode::recordFiles(const std::vector<std::string>& paths) const {
    for (const std::string& path : paths)
        if (std::find(named_->begin(), named_->end(), path) == named_->end()) named_->push_back(path);
}

std::vector<std::string> SceneNode::files() const {
    std::vector<std::string> files;
    auto add = [&](const std::string& file) {
        if (file.empty()) return;
        std::error_code ec;
        const std::string path = std::filesystem::absolute(file, ec).lexically_normal().string();
        if (!ec && std::find(files.begin(), files.end(), path) == files.end()) files.push_back(path);
    };
    std::function<void(const SceneValue&)> visit = [&](const SceneValue& v) {
        if (v.where.file) add(*v.where.file);
        for (const SceneValue& item : v.items) visit(item);
        for (const SceneEntry& entry : v.entries) visit(entry.value);
    };
    visit(*root_);
    for (const std::string& file : *named_) add(file);
    return files;
}

bool SceneNode::has(const std::string& key) const { return isMap() && value_->find(key); }

std::string SceneNode::childPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void SceneNode::requireMap() const {
    if (!isMap()) fail("expected a mapping, got " + describe(*value_));
}

SceneNode SceneNode::child(const std::string& key) const {
    requireMap();
    const SceneValue* value = value_->find(key);
    if (!value) fail("the key '" + key + "' is required");
    used_->insert(key);
    return at(*value, childPath(key));
}

std::optional<SceneNode> SceneNode::optionalChild(const std::string& key) const {
    requireMap();
    if (!value_->find(key)) return std::nullopt;
    return child(key);
}

std::vector<SceneNode> SceneNode::elements() const {
    if (!isSequence()) fail("expected a list, got " + describe(*value_));
    std::vector<SceneNode> out;
    for (size_t i = 0; i < value_->items.size(); ++i) out.push_back(at(value_->items[i], path_ + "[" + std::to_string(i) + "]"));
    return out;
}

std::vector<std::pair<std::string, SceneNode>> SceneNode::entries() const {
    requireMap();
    std::vector<std::pair<std::string, SceneNode>> out;
    for (const SceneEntry& e : value_->entries) {
        used_->insert(e.key);
        out.emplace_back(e.key, at(e.value, childPath(e.key)));
    }
    return out;
}

std::string SceneNode::asString() const {
    if (!isScalar()) fail("expected a string, got " + describe(*value_));
    return value_->text;
}

double SceneNode::asNumber() const {
    double v;
    // YAML's own reading of numbers, whatever file the text came from
    if (!isScalar() || !YAML::convert<double>::decode(YAML::Node(value_->text), v))
        fail("expected a number, got " + describe(*value_));
    if (!std::isfinite(v)) fail("expected a finite number, got " + describe(*value_));
    return v;
}

bool SceneNode::asBool() const {
    bool v;
    if (!isScalar() || !YAML::convert<bool>::decode(YAML::Node(value_->text), v))
        fail("expected true or false, got " + describe(*value_));
    return v;
}

Vec3 SceneNode::asVec3() const {
    if (!isSequence() || value_->items.size() != 3) fail("expected three numbers [x, y, z], got " + describe(*value_));
    auto e = elements();
    return {float(e[0].asNumber()), float(e[1].asNumber()), float(e[2].asNumber())};
}

Rgb SceneNode::asRgb() const {
    if (isScalar()) return Rgb(float(asNumber()));
    if (!isSequence() || value_->items.size() != 3)
        fail("expected a colour [r, g, b] or a single number, got " + describe(*value_));
    auto e = elements();
    return {float(e[0].asNumber()), float(e[1].asNumber()), float(e[2].asNumber())};
}

Transform SceneNode::asTransform() const {
    Transform m;
    for (const SceneNode& op : elements()) {
        auto parts = op.entries();
        if (parts.size() != 1) op.fail("each transform operation is a mapping with one key");
        const auto& [name, value] = parts.front();
        try {
            if (name == "translate") {
                m = m * Transform::translate(value.asVec3());
            } else if (name == "scale") {
                Vec3 s = value.isScalar() ? Vec3(float(value.asNumber())) : value.asVec3();
                if (s.x == 0 || s.y == 0 || s.z == 0) value.fail("a scale of zero is singular");
                m = m * Transform::scale(s);
            } else if (name == "rotate") {
                Transform r = Transform::rotate(value.getVec3("axis"), value.getNumber("angle"));
                value.finish();
                m = m * r;
            } else if (name == "matrix") {
                auto v = value.elements();
                if (v.size() != 16) value.fail("a matrix has 16 numbers, row-major");
                Transform::Matrix a;
                for (int i = 0; i < 16; ++i) a[i / 4][i % 4] = v[i].asNumber();
                m = m * Transform(a);
            } else {
                op.fail("unknown transform operation '" + name + "' (translate, rotate, scale, matrix)");
            }
        } catch (const std::invalid_argument& e) {
            value.fail(e.what());
        }
    }
    return m;
}

std::string SceneNode::getString(const std::string& key) const { return child(key).asString(); }
std::string SceneNode::getString(const std::string& key, const std::string& fallback) const {
    auto c = optionalChild(key);
    return c ? c->asString() : fallback;
}

double SceneNode::getNumber(const std::string& key) const { return child(key).asNumber(); }
double SceneNode::getNumber(const std::string& key, double fallback) const {
    auto c = optionalChild(key);
    return c ? c->asNumber() : fallback;
}

double SceneNode::getNumberIn(const std::string& key, double fallback, double lo, double hi) const {
    auto c = optionalChild(key);
    if (!c) return fallback;
    double v = c->asNumber();
    requireRange(*c, v, lo, hi, "");
    return v;
}

int SceneNode::getInt(const std::string& key, int fallback, int lo, int hi) const {
    return int(getInt64(key, fallback, lo, hi));
}

int64_t SceneNode::getInt64(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) const {
    double v = getNumberIn(key, double(fallback), double(lo), double(hi));
    if (v != std::floor(v)) child(key).fail("expected a whole number");
    return int64_t(v);
}

bool SceneNode::getBool(const std::string& key, bool fallback) const {
    auto c = optionalChild(key);
    return c ? c->asBool() : fallback;
}

Vec3 SceneNode::getVec3(const std::string& key) const { return child(key).asVec3(); }
Vec3 SceneNode::getVec3(const std::string& key, Vec3 fallback) const {
    auto c = optionalChild(key);
    return c ? c->asVec3() : fallback;
}

Rgb SceneNode::getRgb(const std::string& key) const { return child(key).asRgb(); }
Rgb SceneNode::getRgb(const std::string& key, Rgb fallback) const {
    auto c = optionalChild(key);
    return c ? c->asRgb() : fallback;
}

Rgb SceneNode::getRgbIn(const std::string& key, Rgb fallback, float lo, float hi) const {
    auto c = optionalChild(key);
    return c ? c->asRgbIn(lo, hi) : fallback;
}

Rgb SceneNode::asRgbIn(float lo, float hi) const {
    Rgb v = asRgb();
    for (int i = 0; i < 3; ++i) requireRange(*this, v[i], lo, hi, "each component ");
    return v;
}

Transform SceneNode::getTransform(const std::string& key) const {
    auto c = optionalChild(key);
    return c ? c->asTransform() : Transform();
}

void SceneNode::failUnknownKey(const SceneEntry& entry) const {
    throw SceneError(entry.where.location(), childPath(entry.key), "unknown key");
}

void SceneNode::finish() const {
    requireMap();
    for (const SceneEntry& e : value_->entries)
        if (!used_->count(e.key)) failUnknownKey(e);
}

void SceneNode::allowOnly(std::initializer_list<std::string> known) const {
    requireMap();
    for (const SceneEntry& e : value_->entries)
        if (std::find(known.begin(), known.end(), e.key) == known.end()) failUnknownKey(e);
}

void SceneNode::fail(const std::string& reason) const { throw SceneError(location(), path_, reason); }

void SceneNode::failAt(const std::string& key, const std::string& reason) const {
    if (has(key)) child(key).fail(reason);
    throw SceneError(location(), childPath(key), reason);
}

}  // namespace spbpm
