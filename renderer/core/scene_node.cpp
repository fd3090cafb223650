#include "core/scene_node.h"
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace spbpm {
namespace {

SourceLocation locationOf(const YAML::Mark& mark, const std::string& file) {
    if (mark.is_null()) return {file, 0, 0};
    return {file, mark.line + 1, mark.column + 1};
}

std::string describe(const YAML::Node& n) {
    switch (n.Type()) {
        case YAML::NodeType::Map: return "a mapping";
        case YAML::NodeType::Sequence: return "a list";
        case YAML::NodeType::Null: return "nothing";
        case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
        default: return "an undefined value";
    }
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
    try {
        YAML::Node root = YAML::Load(text);
        SceneNode node(root, file, "");
        if (!root.IsMap()) node.fail("the file must be a YAML mapping at the top level");
        return node;
    } catch (const YAML::Exception& e) {
        throw SceneError(locationOf(e.mark, fileName), "", "YAML syntax: " + e.msg);
    }
}

SceneNode::SceneNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

SourceLocation SceneNode::location() const { return locationOf(node_.Mark(), *file_); }

std::string SceneNode::directory() const { return std::filesystem::path(*file_).parent_path().string(); }

std::string SceneNode::resolvePath(const std::string& relative) const {
    std::filesystem::path p(relative);
    if (p.is_absolute()) return p.string();
    return (std::filesystem::path(directory()) / p).lexically_normal().string();
}

bool SceneNode::has(const std::string& key) const { return node_.IsMap() && node_[key]; }

std::string SceneNode::childPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void SceneNode::requireMap() const {
    if (!node_.IsMap()) fail("expected a mapping, got " + describe(node_));
}

SceneNode SceneNode::child(const std::string& key) const {
    requireMap();
    YAML::Node value = node_[key];
    if (!value) fail("the key '" + key + "' is required");
    used_->insert(key);
    return SceneNode(value, file_, childPath(key));
}

std::optional<SceneNode> SceneNode::optionalChild(const std::string& key) const {
    requireMap();
    if (!node_[key]) return std::nullopt;
    return child(key);
}

std::vector<SceneNode> SceneNode::elements() const {
    if (!node_.IsSequence()) fail("expected a list, got " + describe(node_));
    std::vector<SceneNode> out;
    for (size_t i = 0; i < node_.size(); ++i)
        out.emplace_back(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
    return out;
}

std::vector<std::pair<std::string, SceneNode>> SceneNode::entries() const {
    requireMap();
    std::vector<std::pair<std::string, SceneNode>> out;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
        std::string key = it->first.Scalar();
        used_->insert(key);
        out.emplace_back(key, SceneNode(it->second, file_, childPath(key)));
    }
    return out;
}

std::string SceneNode::asString() const {
    if (!node_.IsScalar()) fail("expected a string, got " + describe(node_));
    return node_.Scalar();
}

double SceneNode::asNumber() const {
    double v;
    if (!node_.IsScalar() || !YAML::convert<double>::decode(node_, v))
        fail("expected a number, got " + describe(node_));
    if (!std::isfinite(v)) fail("expected a finite number, got " + describe(node_));
    return v;
}

bool SceneNode::asBool() const {
    bool v;
    if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, v))
        fail("expected true or false, got " + describe(node_));
    return v;
}

Vec3 SceneNode::asVec3() const {
    if (!node_.IsSequence() || node_.size() != 3) fail("expected three numbers [x, y, z], got " + describe(node_));
    auto e = elements();
    return {float(e[0].asNumber()), float(e[1].asNumber()), float(e[2].asNumber())};
}

Rgb SceneNode::asRgb() const {
    if (node_.IsScalar()) return Rgb(float(asNumber()));
    if (!node_.IsSequence() || node_.size() != 3)
        fail("expected a colour [r, g, b] or a single number, got " + describe(node_));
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
                Vec3 s = value.node_.IsScalar() ? Vec3(float(value.asNumber())) : value.asVec3();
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
    if (!c) return fallback;
    Rgb v = c->asRgb();
    for (int i = 0; i < 3; ++i) requireRange(*c, v[i], lo, hi, "each component ");
    return v;
}

Transform SceneNode::getTransform(const std::string& key) const {
    auto c = optionalChild(key);
    return c ? c->asTransform() : Transform();
}

void SceneNode::finish() const {
    requireMap();
    for (auto it = node_.begin(); it != node_.end(); ++it) {
        std::string key = it->first.Scalar();
        if (!used_->count(key))
            throw SceneError(locationOf(it->first.Mark(), *file_), childPath(key), "unknown key");
    }
}

void SceneNode::allowOnly(std::initializer_list<std::string> known) const {
    requireMap();
    for (auto it = node_.begin(); it != node_.end(); ++it) {
        std::string key = it->first.Scalar();
        if (std::find(known.begin(), known.end(), key) == known.end())
            throw SceneError(locationOf(it->first.Mark(), *file_), childPath(key), "unknown key");
    }
}

void SceneNode::fail(const std::string& reason) const { throw SceneError(location(), path_, reason); }

void SceneNode::failAt(const std::string& key, const std::string& reason) const {
    if (has(key)) child(key).fail(reason);
    throw SceneError(location(), childPath(key), reason);
}

}  // namespace spbpm
