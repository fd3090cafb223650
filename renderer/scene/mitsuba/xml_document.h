// Mitsuba 3's scene language, read into objects: the <scene> and what it nests,
// with <include>, <default> and $name substitution (the -D defines win), <path>
// folders for file names, <alias>, id and <ref> (nested, and named as in
// <ref name="interior" id="fog"/>), typed parameters, and <transform>s composed
// as Mitsuba composes them (each operation applied after those above it).
// What the objects mean is translate.h's business; this reads the language only.
// Every error names the file, line and column, and the element.
#pragma once
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include "core/scene_value.h"
#include "core/transform.h"
#include "core/vector.h"
#include "scene/mitsuba/spectrum.h"

namespace spbpm::mitsuba {

/// `-D name=value` on the command line: they win over the file's <default>s.
using Defines = std::map<std::string, std::string>;

/// <spectrum type="blackbody">: Planck's law at `temperature` kelvin (core/blackbody.h).
struct BlackbodySpectrum {
    double temperature = 0;
};

/// One typed parameter, <float name="..." value="..."/> and the like.
struct Parameter {
    enum class Type { Float, Integer, Boolean, String, Rgb, Spectrum, Point, Vector, Transform };

    std::string name;
    Type type = Type::Float;
    std::string text;     // float, integer, boolean, string: the value as written (after $ substitution)
    Vec3 components;      // rgb, a uniform spectrum (its value three times), point, vector
    SampledSpectrum sampled;  // a spectrum given at wavelengths (or from a file); empty for a uniform one
    std::optional<BlackbodySpectrum> blackbody;  // a spectrum of blackbody light
    Transform transform;  // transform
    SourcePosition where;
};

struct Object;

/// A nested object or a reference, under the name it fills in its parent ("" for none).
struct Child {
    std::string name;
    std::shared_ptr<const Object> object;
    SourcePosition where;
};

/// One element that makes a plugin: <bsdf type="diffuse" id="white">, a <shape>, ...
struct Object {
    std::string tag;  // bsdf, shape, emitter, sensor, film, sampler, rfilter, medium, phase, texture, integrator, volume, scene
    std::string type;
    std::string id;
    SourcePosition where;
    std::vector<Parameter> parameters;
    std::vector<Child> children;
    /// The <scene>'s: every file the reader read (the scene, its includes, .spd spectra).
    std::vector<std::string> filesRead;

    /// As the user wrote it, for messages: <bsdf type="diffuse" id="white">.
    std::string describe() const;
};

/// Reads a scene file and all it includes; the result is the <scene> object.
/// Throws SceneError.
Object readDocument(const std::string& path, const Defines& defines);
Object parseDocument(const std::string& text, const std::string& fileName, const Defines& defines);

}  // namespace spbpm::mitsuba
