// One Mitsuba object read as its plugin reads its properties: each typed getter
// checks the parameter's type and marks it read, and finish() rejects whatever
// spbpm did not read, naming it, as Mitsuba rejects an unreferenced property.
// The values come back as spbpm's scene values, at the parameter's position and
// labelled with its Mitsuba name.
#pragma once
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>
#include "scene/mitsuba/xml_document.h"

namespace spbpm::mitsuba {

class Plugin {
public:
    explicit Plugin(const Object& object);

    const Object& object() const { return object_; }
    const std::string& type() const { return object_.type; }
    SourcePosition where() const { return object_.where; }
    [[noreturn]] void fail(const std::string& reason) const;

    bool has(const std::string& name) const;
    std::optional<Parameter::Type> typeOf(const std::string& name) const;
    /// A number (a <float> or an <integer>); nullopt when absent.
    std::optional<SceneValue> number(const std::string& name);
    std::optional<double> numberValue(const std::string& name);
    std::optional<SceneValue> integer(const std::string& name);
    std::optional<bool> boolean(const std::string& name);
    std::optional<std::string> string(const std::string& name);
    /// A colour: an <rgb>, a <spectrum> (uniform, or at wavelengths as Mitsuba's
    /// RGB variants read it: spectrum.h) or a <float>.
    std::optional<SceneValue> colour(const std::string& name);
    /// An emitter's colour. Mitsuba's RGB variants read a uniform <spectrum>
    /// there as light of equal energy at every wavelength, whose sRGB (white
    /// being D65) is v (1.20479, 0.948291, 0.908916); anywhere else as v (1, 1, 1).
    std::optional<SceneValue> emittedColour(const std::string& name);
    /// A <point> or <vector>.
    std::optional<Vec3> vector(const std::string& name);
    std::optional<Transform> transform(const std::string& name);
    /// A value computed from the named parameter, placed at it (or at the
    /// object when it is absent) and labelled with its name.
    SceneValue computed(const std::string& name, SceneValue value) const;

    /// The nested objects with this tag (references included), marked read.
    std::vector<const Child*> children(const std::string& tag);
    /// The nested object with this tag given as parameter `name` (<texture
    /// name="reflectance"> or <ref name="reflectance">), marked read; nullptr if none.
    const Child* namedChild(const std::string& tag, const std::string& name);
    /// Marks every parameter read: a plugin that takes its parameters as hints.
    void acceptAll();
    /// Fails on the first parameter or nested object that nothing read.
    void finish() const;

private:
    const Parameter* find(const std::string& name, std::initializer_list<Parameter::Type> types, const char* expected);
    SceneValue scalarOf(const Parameter& p) const;
    std::string label(const std::string& name) const;

    const Object& object_;
    std::vector<bool> readParameters_, readChildren_;
};

/// A number's text as spbpm reads it back exactly.
std::string numberText(double v);
/// [x, y, z] or [r, g, b] at a position, with a label.
SceneValue tripleValue(Vec3 v, const SourcePosition& where, const std::string& label);

}  // namespace spbpm::mitsuba
