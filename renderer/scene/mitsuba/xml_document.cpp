#include "scene/mitsuba/xml_document.h"
#include <pugixml.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

namespace spbpm::mitsuba {
namespace {

namespace fs = std::filesystem;

constexpr int kMostNestedIncludes = 32;

const std::set<std::string> kObjectTags = {"bsdf",    "shape",   "emitter",    "sensor", "film",
                                           "sampler", "rfilter", "medium",     "phase",  "texture",
                                           "integrator", "volume"};

const std::map<std::string, Parameter::Type> kParameterTags = {
    {"float", Parameter::Type::Float},   {"integer", Parameter::Type::Integer},
    {"boolean", Parameter::Type::Boolean}, {"string", Parameter::Type::String},
    {"rgb", Parameter::Type::Rgb},       {"color", Parameter::Type::Rgb},
    {"spectrum", Parameter::Type::Spectrum}, {"point", Parameter::Type::Point},
    {"vector", Parameter::Type::Vector},
};

/// One file's text, for turning pugixml's offsets into lines and columns.
struct SourceFile {
    std::shared_ptr<const std::string> name;
    std::string text;
    std::vector<size_t> lineStarts{0};
    bool legacy = false;  // written for Mitsuba 0.x (version below 2): its names are upgraded as Mitsuba 3 does

    SourceFile(const std::string& fileName, std::string contents)
        : name(std::make_shared<const std::string>(fileName)), text(std::move(contents)) {
        for (size_t i = 0; i < text.size(); ++i)
            if (text[i] == '\n') lineStarts.push_back(i + 1);
    }

    SourcePosition at(ptrdiff_t offset) const {
        if (offset < 0) return {name, 0, 0};
        auto line = std::upper_bound(lineStarts.begin(), lineStarts.end(), size_t(offset)) - lineStarts.begin();
        // pugixml points at the element's name; the column is that of its '<'
        return {name, int(line), int(size_t(offset) - lineStarts[size_t(line) - 1])};
    }
};

std::string describeElement(const pugi::xml_node& node) {
    std::string s = std::string("<") + node.name();
    for (const char* key : {"type", "name", "id"})
        if (auto a = node.attribute(key)) s += std::string(" ") + key + "=\"" + a.value() + "\"";
    return s + ">";
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r\n"), e = s.find_last_not_of(" \t\r\n");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

/// Numbers separated by commas and/or white space; nullopt when one is not a number.
std::optional<std::vector<double>> parseNumbers(const std::string& text) {
    std::vector<double> out;
    std::string s = text;
    std::replace(s.begin(), s.end(), ',', ' ');
    std::istringstream in(s);
    in.imbue(std::locale::classic());
    for (std::string word; in >> word;) {
        char* end = nullptr;
        double v = std::strtod(word.c_str(), &end);
        if (end != word.c_str() + word.size() || !std::isfinite(v)) return std::nullopt;
        out.push_back(v);
    }
    return out;
}

Vec3 vec3Of(const std::vector<double>& v) { return {float(v[0]), float(v[1]), float(v[2])}; }

/// The whole of a regular file (a folder or a device is none).
std::optional<std::string> regularFileText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::error_code error;
    if (!in || !fs::is_regular_file(path, error)) return std::nullopt;
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

/// Mitsuba 3's upgrade of a 0.x name: an underscore where a lower-case letter meets
/// an upper-case one, and that upper-case run in lower case (toWorld: to_world, intIOR: int_ior).
std::string snakeCase(const std::string& name) {
    std::string out;
    for (size_t i = 0; i < name.size(); ++i) {
        const auto c = static_cast<unsigned char>(name[i]);
        if (std::isupper(c) && i > 0 && std::islower(static_cast<unsigned char>(name[i - 1]))) out += '_';
        out += char(std::tolower(c));
    }
    return out;
}

/// Mitsuba's coordinate_system(n).first: the up a <lookat> without one takes.
Vec3 someUp(Vec3 n) {
    const float sign = std::copysign(1.0f, n.z), a = -1 / (sign + n.z), b = n.x * n.y * a;
    return {1 + sign * n.x * n.x * a, sign * b, -sign * n.x};
}

class Reader {
public:
    explicit Reader(const Defines& defines) : defines_(defines) {}

    Object readFile(const std::string& path) {
        auto text = regularFileText(path);
        if (!text) throw SceneError({path, 0, 0}, "", "cannot open the file");
        return readText(std::move(*text), path);
    }

    Object readText(std::string text, const std::string& fileName) {
        Object scene;
        scene.tag = "scene";
        files_.push_back(std::make_unique<SourceFile>(fileName, std::move(text)));
        scene.where = {files_.back()->name, 1, 1};
        readSceneFile(*files_.back(), scene, 0);
        resolveReferences();
        for (const auto& f : files_) scene.filesRead.push_back(*f->name);
        scene.filesRead.insert(scene.filesRead.end(), spectra_.begin(), spectra_.end());
        return scene;
    }

private:
    struct PendingReference {
        Object* parent;
        size_t child;
        std::string id;
        SourcePosition where;
        std::string element;
    };

    [[noreturn]] void fail(const pugi::xml_node& node, const SourceFile& file, const std::string& reason) const {
        throw SceneError(file.at(node.offset_debug()).location(), describeElement(node), reason);
    }

    /// A document's <scene>, whose children join `scene` (an include's join its includer's).
    void readSceneFile(SourceFile& file, Object& scene, int depth) {
        pugi::xml_document doc;
        constexpr unsigned kOptions = pugi::parse_cdata | pugi::parse_escapes | pugi::parse_wconv_attribute;
        pugi::xml_parse_result parsed = doc.load_buffer(file.text.data(), file.text.size(), kOptions);
        if (!parsed)
            throw SceneError(file.at(parsed.offset).location(), "", std::string("XML syntax: ") + parsed.description());
        pugi::xml_node root = doc.document_element();
        if (std::string(root.name()) != "scene") fail(root, file, "the top-level element must be <scene>");
        if (!root.attribute("version")) fail(root, file, "a <scene> says which Mitsuba version it is written for (version=\"3.0.0\")");
        checkVersion(root, file, *this);
        for (pugi::xml_attribute a : root.attributes())
            if (std::string(a.name()) != "version") fail(root, file, std::string("unknown attribute '") + a.name() + "'");
        for (pugi::xml_node child : root.children()) {
            if (child.type() != pugi::node_element) continue;
            const std::string tag = child.name();
            if (tag == "include") include(child, file, scene, depth);
            else readElement(child, file, scene, depth);
        }
    }

    /// Version 2 and 3 scenes are read as written; older ones have their names upgraded.
    static void checkVersion(const pugi::xml_node& root, SourceFile& file, const Reader& reader) {
        auto v = parseNumbers(std::string(root.attribute("version").value()).substr(0, 1));
        if (!v || v->size() != 1) reader.fail(root, file, "version must be a version number such as 3.0.0");
        file.legacy = v->front() < 2;
    }

    void include(const pugi::xml_node& node, const SourceFile& file, Object& scene, int depth) {
        if (depth >= kMostNestedIncludes) fail(node, file, "includes nest more than 32 deep (does a file include itself?)");
        const std::string path = resolveFile(file, attribute(node, file, "filename"));
        auto text = regularFileText(path);
        if (!text) fail(node, file, "cannot open '" + path + "' as a file");
        files_.push_back(std::make_unique<SourceFile>(path, std::move(*text)));
        readSceneFile(*files_.back(), scene, depth + 1);
    }

    /// A child element of an object (or of the scene): a parameter, an object, a
    /// reference, or one of the language's own elements.
    void readElement(const pugi::xml_node& node, const SourceFile& file, Object& parent, int depth) {
        const std::string tag = node.name();
        if (tag == "default") {
            const std::string name = attribute(node, file, "name", false);
            if (!defines_.count(name)) defines_[name] = attribute(node, file, "value", false);
        } else if (tag == "path") {
            searchPaths_.push_back((fs::path(*file.name).parent_path() / attribute(node, file, "value")).string());
        } else if (tag == "alias") {
            aliases_.push_back({attribute(node, file, "id"), attribute(node, file, "as"), file.at(node.offset_debug()),
                                describeElement(node)});
        } else if (tag == "ref") {
            parent.children.push_back({nameOf(node, file), nullptr, file.at(node.offset_debug())});
            pending_.push_back({&parent, parent.children.size() - 1, attribute(node, file, "id"),
                                file.at(node.offset_debug()), describeElement(node)});
        } else if (tag == "transform") {
            parent.parameters.push_back(readTransform(node, file));
        } else if (tag == "spectrum" && node.attribute("type")) {
            parent.parameters.push_back(readSpectrumPlugin(node, file));
        } else if (kParameterTags.count(tag)) {
            parent.parameters.push_back(readParameter(node, file, kParameterTags.at(tag)));
        } else if (kObjectTags.count(tag)) {
            auto object = readObject(node, file, depth);
            parent.children.push_back({nameOf(node, file), object, object->where});
        } else {
            fail(node, file, "unknown element <" + tag + ">");
        }
    }

    std::shared_ptr<Object> readObject(const pugi::xml_node& node, const SourceFile& file, int depth) {
        auto object = std::make_shared<Object>();
        object->tag = node.name();
        object->type = attribute(node, file, "type");
        object->id = optionalAttribute(node, file, "id");
        object->where = file.at(node.offset_debug());
        for (pugi::xml_attribute a : node.attributes()) {
            const std::string key = a.name();
            if (key != "type" && key != "id" && key != "name") fail(node, file, "unknown attribute '" + key + "'");
        }
        for (pugi::xml_node child : node.children())
            if (child.type() == pugi::node_element) readElement(child, file, *object, depth);
        if (!object->id.empty()) {
            if (byId_.count(object->id)) fail(node, file, "the id '" + object->id + "' is already taken");
            byId_[object->id] = object;
        }
        return object;
    }

    /// <spectrum type="blackbody" name="..."> and its <float>s: the only spectrum
    /// plugin a scene must write out in full (Mitsuba's others are its <spectrum value>).
    Parameter readSpectrumPlugin(const pugi::xml_node& node, const SourceFile& file) {
        const std::string type = attribute(node, file, "type");
        if (type != "blackbody")
            fail(node, file, "spbpm does not read the spectrum plugin '" + type + "' (it reads blackbody, and <spectrum value=...>)");
        Parameter p;
        p.name = nameOf(node, file);
        if (p.name.empty()) fail(node, file, "the attribute 'name' is required");
        p.type = Parameter::Type::Spectrum;
        p.where = file.at(node.offset_debug());
        BlackbodySpectrum b;
        bool hasTemperature = false;
        for (pugi::xml_node child : node.children()) {
            if (child.type() != pugi::node_element) continue;
            if (std::string(child.name()) != "float") fail(child, file, "a blackbody takes one <float>, its temperature");
            const Parameter f = readParameter(child, file, Parameter::Type::Float);
            if (f.name != "temperature") fail(child, file, "a blackbody has no parameter '" + f.name + "' (Mitsuba 3's takes a temperature only)");
            b.temperature = number(child, file, f.text);
            hasTemperature = true;
        }
        if (!hasTemperature) fail(node, file, "give the blackbody's <float name=\"temperature\"> in kelvin");
        if (!(b.temperature > 0)) fail(node, file, "the temperature must be positive kelvin");
        p.blackbody = b;
        return p;
    }

    Parameter readParameter(const pugi::xml_node& node, const SourceFile& file, Parameter::Type type) {
        Parameter p;
        p.name = nameOf(node, file);
        if (p.name.empty()) fail(node, file, "the attribute 'name' is required");
        p.type = type;
        p.where = file.at(node.offset_debug());
        using T = Parameter::Type;
        if (type == T::Point || type == T::Vector) {
            p.components = triple(node, file, 0);
            return p;
        }
        if (type == T::Spectrum && node.attribute("filename")) {
            p.sampled = spectrumFile(node, file, resolveFile(file, attribute(node, file, "filename")));
            return p;
        }
        p.text = trim(attribute(node, file, "value"));
        switch (type) {
            case T::Float: number(node, file, p.text); break;
            case T::Integer:
                if (number(node, file, p.text) != std::floor(number(node, file, p.text))) fail(node, file, "expected a whole number, got '" + p.text + "'");
                break;
            case T::Boolean: {
                std::string lower = p.text;
                std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
                if (lower != "true" && lower != "false") fail(node, file, "expected true or false, got '" + p.text + "'");
                p.text = lower;
                break;
            }
            case T::String:
                if (p.name == "filename") p.text = resolveFile(file, p.text);
                break;
            case T::Rgb: p.components = colour(node, file, p.text); break;
            case T::Spectrum:
                if (p.text.find(':') != std::string::npos) p.sampled = sampledSpectrum(node, file, p.text);
                else p.components = uniformSpectrum(node, file, p.text);
                break;
            default: break;
        }
        return p;
    }

    double number(const pugi::xml_node& node, const SourceFile& file, const std::string& text) const {
        auto v = parseNumbers(text);
        if (!v || v->size() != 1) fail(node, file, "expected a number, got '" + text + "'");
        return v->front();
    }

    Vec3 colour(const pugi::xml_node& node, const SourceFile& file, const std::string& text) const {
        auto v = parseNumbers(text);
        if (v && v->size() == 1) return Vec3(float(v->front()));
        if (!v || v->size() != 3) fail(node, file, "expected three numbers 'r, g, b' (or one), got '" + text + "'");
        return vec3Of(*v);
    }

    /// "400:0.1, 500:0.5, ...": wavelengths in nm, strictly increasing, at least two.
    SampledSpectrum sampledSpectrum(const pugi::xml_node& node, const SourceFile& file, const std::string& text) const {
        SampledSpectrum s;
        std::string list = text;
        std::replace(list.begin(), list.end(), ',', ' ');
        std::istringstream in(list);
        for (std::string pair; in >> pair;) {
            const auto colon = pair.find(':');
            auto w = parseNumbers(pair.substr(0, colon)), v = parseNumbers(colon == std::string::npos ? "" : pair.substr(colon + 1));
            if (!w || !v || w->size() != 1 || v->size() != 1) fail(node, file, "expected wavelength:value pairs, got '" + pair + "'");
            s.wavelengths.push_back(w->front());
            s.values.push_back(v->front());
        }
        checkSpectrum(node, file, s);
        return s;
    }

    /// A .spd file: a wavelength and a value on each line; '#' starts a comment.
    SampledSpectrum spectrumFile(const pugi::xml_node& node, const SourceFile& file, const std::string& path) const {
        auto text = regularFileText(path);
        if (!text) fail(node, file, "cannot open '" + path + "' as a file");
        spectra_.push_back(path);
        std::istringstream in(*text);
        SampledSpectrum s;
        for (std::string line; std::getline(in, line);) {
            line = trim(line.substr(0, line.find('#')));
            if (line.empty()) continue;
            auto v = parseNumbers(line);
            if (!v || v->size() != 2) fail(node, file, "'" + path + "': expected a wavelength and a value, got '" + line + "'");
            s.wavelengths.push_back((*v)[0]);
            s.values.push_back((*v)[1]);
        }
        checkSpectrum(node, file, s);
        return s;
    }

    void checkSpectrum(const pugi::xml_node& node, const SourceFile& file, const SampledSpectrum& s) const {
        if (s.wavelengths.size() < 2) fail(node, file, "a sampled spectrum needs at least two wavelengths");
        for (size_t i = 1; i < s.wavelengths.size(); ++i)
            if (!(s.wavelengths[i] > s.wavelengths[i - 1])) fail(node, file, "the wavelengths must increase");
    }

    Vec3 uniformSpectrum(const pugi::xml_node& node, const SourceFile& file, const std::string& text) const {
        auto v = parseNumbers(text);
        if (!v || v->size() != 1) fail(node, file, "expected one number (a uniform spectrum), got '" + text + "'");
        return Vec3(float(v->front()));
    }

    /// x, y, z from value="x, y, z" or from x=, y=, z= attributes (each `missing` when left out).
    Vec3 triple(const pugi::xml_node& node, const SourceFile& file, float missing) const {
        if (node.attribute("value")) {
            auto v = parseNumbers(attribute(node, file, "value"));
            if (!v || v->size() != 3) fail(node, file, "expected three numbers 'x, y, z'");
            return vec3Of(*v);
        }
        Vec3 out(missing);
        const char* axes[3] = {"x", "y", "z"};
        for (int i = 0; i < 3; ++i)
            if (node.attribute(axes[i])) out[i] = float(number(node, file, attribute(node, file, axes[i])));
        return out;
    }

    Vec3 vectorAttribute(const pugi::xml_node& node, const SourceFile& file, const char* key) const {
        auto v = parseNumbers(attribute(node, file, key));
        if (!v || v->size() != 3) fail(node, file, std::string("'") + key + "' must be three numbers 'x, y, z'");
        return vec3Of(*v);
    }

    /// Each operation acts after those above it: M = op_n ... op_2 op_1.
    Parameter readTransform(const pugi::xml_node& node, const SourceFile& file) const {
        Parameter p;
        p.name = nameOf(node, file);
        if (p.name.empty()) fail(node, file, "the attribute 'name' is required");
        p.type = Parameter::Type::Transform;
        p.where = file.at(node.offset_debug());
        for (pugi::xml_node op : node.children()) {
            if (op.type() != pugi::node_element) continue;
            try {
                p.transform = operation(op, file) * p.transform;
            } catch (const std::invalid_argument& e) {
                fail(op, file, e.what());
            }
        }
        return p;
    }

    Transform operation(const pugi::xml_node& op, const SourceFile& file) const {
        const std::string tag = file.legacy && std::string(op.name()) == "lookAt" ? "lookat" : op.name();
        if (tag == "translate") return Transform::translate(triple(op, file, 0));
        if (tag == "scale") {
            if (auto v = parseNumbers(optionalAttribute(op, file, "value")); v && v->size() == 1) return Transform::scale(Vec3(float(v->front())));
            return Transform::scale(triple(op, file, 1));
        }
        if (tag == "rotate") return Transform::rotate(triple(op, file, 0), number(op, file, attribute(op, file, "angle")));
        if (tag == "matrix") return matrix(op, file);
        if (tag == "lookat") {
            Vec3 origin = vectorAttribute(op, file, "origin"), target = vectorAttribute(op, file, "target");
            Vec3 up = op.attribute("up") ? vectorAttribute(op, file, "up") : someUp(normalize(target - origin));
            return Transform::lookAt(origin, target, up);
        }
        fail(op, file, "unknown transform operation <" + tag + "> (translate, rotate, scale, matrix, lookat)");
    }

    Transform matrix(const pugi::xml_node& op, const SourceFile& file) const {
        auto v = parseNumbers(attribute(op, file, "value"));
        if (!v || (v->size() != 16 && v->size() != 9)) fail(op, file, "a matrix has 16 numbers (or 9), row by row");
        const int n = v->size() == 16 ? 4 : 3;
        Transform::Matrix m{};
        m[3][3] = 1;
        for (int i = 0; i < n * n; ++i) m[i / n][i % n] = (*v)[size_t(i)];
        return Transform(m);
    }

    /// An attribute with every $name replaced by its define.
    std::string attribute(const pugi::xml_node& node, const SourceFile& file, const char* key, bool substitute = true) const {
        pugi::xml_attribute a = node.attribute(key);
        if (!a) fail(node, file, std::string("the attribute '") + key + "' is required");
        return substitute ? substituted(node, file, a.value()) : std::string(a.value());
    }

    /// The name it fills in its parent ("" for none), upgraded in a Mitsuba 0.x file.
    std::string nameOf(const pugi::xml_node& node, const SourceFile& file) const {
        const std::string name = optionalAttribute(node, file, "name");
        return file.legacy ? snakeCase(name) : name;
    }

    std::string optionalAttribute(const pugi::xml_node& node, const SourceFile& file, const char* key) const {
        return node.attribute(key) ? attribute(node, file, key) : std::string();
    }

    std::string substituted(const pugi::xml_node& node, const SourceFile& file, const std::string& text) const {
        std::string out;
        for (size_t i = 0; i < text.size(); ++i) {
            if (text[i] != '$') {
                out += text[i];
                continue;
            }
            size_t end = i + 1;
            while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) || text[end] == '_')) ++end;
            const std::string name = text.substr(i + 1, end - i - 1);
            auto it = defines_.find(name);
            if (name.empty() || it == defines_.end())
                fail(node, file, "'$" + name + "' is not defined (give it a <default> or -D " + name + "=VALUE)");
            out += it->second;
            i = end - 1;
        }
        return out;
    }

    /// The folder of the file that names it, then each <path> folder, as Mitsuba's
    /// file resolver. The path is absolute: the scene's own keys resolve relative
    /// paths against the scene's folder, which a path from an included file or a
    /// <path> folder must not be (nor a scene named relative to the working folder).
    std::string resolveFile(const SourceFile& file, const std::string& name) const {
        fs::path p(name);
        if (p.is_absolute()) return p.string();
        std::vector<fs::path> folders{fs::path(*file.name).parent_path()};
        for (const std::string& s : searchPaths_) folders.emplace_back(s);
        for (const fs::path& folder : folders)
            if (fs::exists(folder / p)) return fs::absolute(folder / p).lexically_normal().string();
        return fs::absolute(folders.front() / p).lexically_normal().string();
    }

    /// Links every <ref> to its object. An object that would contain itself is
    /// an error; on any error the links are undone, so that no cycle of objects
    /// outlives it.
    void resolveReferences() {
        try {
            linkReferences();
            for (const PendingReference& r : pending_)
                if (contains(*r.parent->children[r.child].object, r.parent))
                    throw SceneError(r.where.location(), r.element, "the reference to '" + r.id + "' makes an object contain itself");
        } catch (...) {
            for (const PendingReference& r : pending_) r.parent->children[r.child].object.reset();
            throw;
        }
    }

    /// Whether `object` is `target` or holds it, through children and references.
    static bool contains(const Object& object, const Object* target) {
        std::set<const Object*> seen;
        std::vector<const Object*> stack{&object};
        while (!stack.empty()) {
            const Object* o = stack.back();
            stack.pop_back();
            if (o == target) return true;
            if (!seen.insert(o).second) continue;
            for (const Child& c : o->children)
                if (c.object) stack.push_back(c.object.get());
        }
        return false;
    }

    void linkReferences() {
        for (const Alias& a : aliases_) {
            auto it = byId_.find(a.id);
            if (it == byId_.end()) throw SceneError(a.where.location(), a.element, "no object has the id '" + a.id + "'");
            if (byId_.count(a.as)) throw SceneError(a.where.location(), a.element, "the id '" + a.as + "' is already taken");
            byId_[a.as] = it->second;
        }
        for (const PendingReference& r : pending_) {
            auto it = byId_.find(r.id);
            if (it == byId_.end()) throw SceneError(r.where.location(), r.element, "no object has the id '" + r.id + "'");
            r.parent->children[r.child].object = it->second;
        }
    }

    struct Alias {
        std::string id, as;
        SourcePosition where;
        std::string element;
    };

    Defines defines_;
    std::vector<std::unique_ptr<SourceFile>> files_;  // kept while reading: positions name their files
    mutable std::vector<std::string> spectra_;         // the .spd files read
    std::map<std::string, std::shared_ptr<Object>> byId_;
    std::vector<PendingReference> pending_;
    std::vector<Alias> aliases_;
    std::vector<std::string> searchPaths_;
};

}  // namespace

std::string Object::describe() const {
    std::string s = "<" + tag;
    if (!type.empty()) s += " type=\"" + type + "\"";
    if (!id.empty()) s += " id=\"" + id + "\"";
    return s + ">";
}

Object readDocument(const std::string& path, const Defines& defines) { return Reader(defines).readFile(path); }

Object parseDocument(const std::string& text, const std::string& fileName, const Defines& defines) {
    return Reader(defines).readText(text, fileName);
}

}  // namespace spbpm::mitsuba
