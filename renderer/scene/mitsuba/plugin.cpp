#include "scene/mitsuba/plugin.h"
#include <cstdio>
#include "core/blackbody.h"

namespace spbpm::mitsuba {
namespace {

const char* typeName(Parameter::Type t) {
    switch (t) {
        case Parameter::Type::Float: return "<float>";
        case Parameter::Type::Integer: return "<integer>";
        case Parameter::Type::Boolean: return "<boolean>";
        case Parameter::Type::String: return "<string>";
        case Parameter::Type::Rgb: return "<rgb>";
        case Parameter::Type::Spectrum: return "<spectrum>";
        case Parameter::Type::Point: return "<point>";
        case Parameter::Type::Vector: return "<vector>";
        case Parameter::Type::Transform: return "<transform>";
    }
    return "a parameter";
}

}  // namespace

std::string numberText(double v) {
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", v);
    return text;
}

SceneValue tripleValue(Vec3 v, const SourcePosition& where, const std::string& label) {
    SceneValue list = SceneValue::list(where);
    for (int i = 0; i < 3; ++i) list.items.push_back(SceneValue::scalar(numberText(v[i]), where));
    list.label = label;
    return list;
}

Plugin::Plugin(const Object& object)
    : object_(object), readParameters_(object.parameters.size()), readChildren_(object.children.size()) {}

void Plugin::fail(const std::string& reason) const {
    throw SceneError(object_.where.location(), object_.describe(), reason);
}

std::string Plugin::label(const std::string& name) const { return object_.describe() + "." + name; }

bool Plugin::has(const std::string& name) const { return typeOf(name).has_value(); }

const Parameter* Plugin::find(const std::string& name, std::initializer_list<Parameter::Type> types, const char* expected) {
    for (size_t i = 0; i < object_.parameters.size(); ++i) {
        const Parameter& p = object_.parameters[i];
        if (p.name != name) continue;
        readParameters_[i] = true;
        for (Parameter::Type t : types)
            if (p.type == t) return &p;
        throw SceneError(p.where.location(), label(name),
                         std::string("expected ") + expected + ", got " + typeName(p.type));
    }
    return nullptr;
}

SceneValue Plugin::scalarOf(const Parameter& p) const {
    SceneValue v = SceneValue::scalar(p.text, p.where);
    v.label = label(p.name);
    return v;
}

namespace {

void placeAt(SceneValue& v, const SourcePosition& where) {
    v.where = where;
    for (SceneValue& item : v.items) placeAt(item, where);
    for (SceneEntry& e : v.entries) {
        e.where = where;
        placeAt(e.value, where);
    }
}

}  // namespace

SceneValue Plugin::computed(const std::string& name, SceneValue value) const {
    SourcePosition where = object_.where;
    for (const Parameter& p : object_.parameters)
        if (p.name == name) where = p.where;
    placeAt(value, where);
    value.label = label(name);
    return value;
}

std::optional<Parameter::Type> Plugin::typeOf(const std::string& name) const {
    for (const Parameter& p : object_.parameters)
        if (p.name == name) return p.type;
    return std::nullopt;
}

std::optional<SceneValue> Plugin::number(const std::string& name) {
    const Parameter* p = find(name, {Parameter::Type::Float, Parameter::Type::Integer}, "a <float>");
    if (!p) return std::nullopt;
    return scalarOf(*p);
}

std::optional<double> Plugin::numberValue(const std::string& name) {
    const Parameter* p = find(name, {Parameter::Type::Float, Parameter::Type::Integer}, "a <float>");
    if (!p) return std::nullopt;
    return std::stod(p->text);
}

std::optional<SceneValue> Plugin::integer(const std::string& name) {
    const Parameter* p = find(name, {Parameter::Type::Integer}, "an <integer>");
    if (!p) return std::nullopt;
    return scalarOf(*p);
}

std::optional<bool> Plugin::boolean(const std::string& name) {
    const Parameter* p = find(name, {Parameter::Type::Boolean}, "a <boolean>");
    if (!p) return std::nullopt;
    return p->text == "true";
}

std::optional<std::string> Plugin::string(const std::string& name) {
    const Parameter* p = find(name, {Parameter::Type::String}, "a <string>");
    if (!p) return std::nullopt;
    return p->text;
}

std::optional<SceneValue> Plugin::colour(const std::string& name) {
    const Parameter* p = find(name, {Parameter::Type::Rgb, Parameter::Type::Spectrum, Parameter::Type::Float},
                              "an <rgb>, a <spectrum> or a <float>");
    if (!p) return std::nullopt;
    if (p->type == Parameter::Type::Float) return scalarOf(*p);
    if (p->blackbody)
        throw SceneError(p->where.location(), label(name),
                         "a blackbody spectrum is light: give it as an emitter's radiance, intensity or irradiance (as Mitsuba takes it)");
    if (!p->sampled.wavelengths.empty()) {
        // Mitsuba reads the conductors' indices unbounded, every other colour as a reflectance
        const bool index = name == "eta" || name == "k";
        return tripleValue(spectrumToSrgb(p->sampled, index ? SpectrumRole::Unbounded : SpectrumRole::Reflectance), p->where, label(name));
    }
    return tripleValue(p->components, p->where, label(name));
}

std::optional<SceneValue> Plugin::emittedColour(const std::string& name) {
    static const float kEqualEnergyInSrgb[3] = {1.20479f, 0.948291f, 0.908916f};
    if (typeOf(name) != Parameter::Type::Spectrum) return colour(name);
    const Parameter* p = find(name, {Parameter::Type::Spectrum}, "a <spectrum>");
    if (const auto& b = p->blackbody) return tripleValue(blackbodyRgb(b->temperature), p->where, label(name));
    if (!p->sampled.wavelengths.empty()) return tripleValue(spectrumToSrgb(p->sampled, SpectrumRole::Emission), p->where, label(name));
    const Vec3 v = p->components;  // a uniform spectrum: its value thrice
    return tripleValue({v.x * kEqualEnergyInSrgb[0], v.y * kEqualEnergyInSrgb[1], v.z * kEqualEnergyInSrgb[2]}, p->where, label(name));
}

std::optional<Vec3> Plugin::vector(const std::string& name) {
    const Parameter* p = find(name, {Parameter::Type::Point, Parameter::Type::Vector}, "a <point> or a <vector>");
    if (!p) return std::nullopt;
    return p->components;
}

std::optional<Transform> Plugin::transform(const std::string& name) {
    const Parameter* p = find(name, {Parameter::Type::Transform}, "a <transform>");
    if (!p) return std::nullopt;
    return p->transform;
}

std::vector<const Child*> Plugin::children(const std::string& tag) {
    std::vector<const Child*> out;
    for (size_t i = 0; i < object_.children.size(); ++i)
        if (object_.children[i].object->tag == tag) {
            readChildren_[i] = true;
            out.push_back(&object_.children[i]);
        }
    return out;
}

const Child* Plugin::namedChild(const std::string& tag, const std::string& name) {
    for (size_t i = 0; i < object_.children.size(); ++i)
        if (object_.children[i].object->tag == tag && object_.children[i].name == name) {
            readChildren_[i] = true;
            return &object_.children[i];
        }
    return nullptr;
}

void Plugin::acceptAll() { readParameters_.assign(readParameters_.size(), true); }

void Plugin::finish() const {
    for (size_t i = 0; i < object_.parameters.size(); ++i)
        if (!readParameters_[i]) {
            const Parameter& p = object_.parameters[i];
            throw SceneError(p.where.location(), label(p.name),
                             "spbpm does not support this parameter of " + object_.describe());
        }
    for (size_t i = 0; i < object_.children.size(); ++i)
        if (!readChildren_[i]) {
            const Child& c = object_.children[i];
            const std::string what = c.object->describe() + (c.name.empty() ? "" : " as '" + c.name + "'");
            throw SceneError(c.where.location(), object_.describe(), "spbpm does not support a nested " + what + " here");
        }
}

}  // namespace spbpm::mitsuba
