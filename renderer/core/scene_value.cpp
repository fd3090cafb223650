#include "core/scene_value.h"

namespace spbpm {

SceneValue SceneValue::scalar(std::string text, SourcePosition where) {
    SceneValue v;
    v.kind = Kind::Scalar;
    v.text = std::move(text);
    v.where = std::move(where);
    return v;
}

SceneValue SceneValue::list(SourcePosition where) {
    SceneValue v;
    v.kind = Kind::List;
    v.where = std::move(where);
    return v;
}

SceneValue SceneValue::map(SourcePosition where) {
    SceneValue v;
    v.kind = Kind::Map;
    v.where = std::move(where);
    return v;
}

const SceneValue* SceneValue::find(const std::string& key) const {
    for (const SceneEntry& e : entries)
        if (e.key == key) return &e.value;
    return nullptr;
}

SceneValue& SceneValue::add(const std::string& key, SceneValue value) {
    SourcePosition at = value.where.line > 0 ? value.where : where;
    entries.push_back({key, std::move(at), std::move(value)});
    return entries.back().value;
}

}  // namespace spbpm
