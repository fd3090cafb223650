#include "scene/mitsuba/translate.h"
#include <algorithm>
#include <map>
#include <set>
#include "scene/mitsuba/plugin.h"

namespace spbpm::mitsuba {
namespace {

/// spbpm's deepest path; Mitsuba's max_depth -1 (its default) means no limit.
constexpr int kUnlimitedDepth = 65535;

/// Mitsuba's named indices of refraction (its ior.h: Hecht, Optics).
const std::map<std::string, double> kNamedIors = {
    {"vacuum", 1.0},           {"helium", 1.000036},      {"hydrogen", 1.000132},
    {"air", 1.000277},         {"carbon dioxide", 1.00045}, {"water", 1.3330},
    {"acetone", 1.36},         {"ethanol", 1.361},        {"carbon tetrachloride", 1.461},
    {"glycerol", 1.4729},      {"benzene", 1.501},        {"silicone oil", 1.52045},
    {"bromine", 1.661},        {"water ice", 1.31},       {"fused quartz", 1.458},
    {"pyrex", 1.470},          {"acrylic glass", 1.49},   {"polypropylene", 1.49},
    {"bk7", 1.5046},           {"sodium chloride", 1.544}, {"amber", 1.55},
    {"pet", 1.5750},           {"diamond", 2.419},
};

const std::vector<std::string> kPathIntegrators = {"path", "volpath", "volpathmis", "ptracer", "direct", "moment"};

SceneValue text(const std::string& s, const SourcePosition& where) { return SceneValue::scalar(s, where); }
SceneValue number(double v, const SourcePosition& where) { return SceneValue::scalar(numberText(v), where); }

/// A transform as spbpm writes one: a list holding one row-major matrix.
SceneValue transformValue(const Transform& m, const SourcePosition& where) {
    SceneValue entries = SceneValue::list(where);
    for (const auto& row : m.matrix())
        for (double v : row) entries.items.push_back(number(v, where));
    SceneValue op = SceneValue::map(where);
    op.add("matrix", std::move(entries));
    SceneValue list = SceneValue::list(where);
    list.items.push_back(std::move(op));
    return list;
}

/// A typed object map at the object's position, labelled with its XML element.
SceneValue objectMap(const Plugin& plugin, const std::string& type) {
    SceneValue map = SceneValue::map(plugin.where());
    map.label = plugin.object().describe();
    map.add("type", text(type, plugin.where()));
    return map;
}

void addIf(SceneValue& map, const std::string& key, std::optional<SceneValue> value) {
    if (value) map.add(key, std::move(*value));
}

/// The plugin's <boolean> `name`, if given, as `key` of map.
void addBoolean(Plugin& p, SceneValue& map, const std::string& name, const std::string& key) {
    if (auto on = p.boolean(name)) map.add(key, p.computed(name, text(*on ? "true" : "false", {})));
}

[[noreturn]] void unsupported(const Plugin& plugin, const std::string& kind, const std::string& supported) {
    plugin.fail("spbpm does not render the " + kind + " '" + plugin.type() + "' (it reads " + supported + ")");
}

class Translator {
public:
    SceneValue run(const Object& scene) {
        root_ = SceneValue::map(scene.where);
        materials_ = SceneValue::map(scene.where);
        media_ = SceneValue::map(scene.where);
        shapes_ = SceneValue::list(scene.where);
        lights_ = SceneValue::list(scene.where);
        render_ = SceneValue::map(scene.where);
        maxDepth_ = number(kUnlimitedDepth, scene.where);  // Mitsuba's default path tracer
        Plugin plugin(scene);
        for (const Child* c : plugin.children("integrator")) integrator(*c->object);
        if (auto sensors = plugin.children("sensor"); !sensors.empty()) sensor(*sensors.front()->object);
        for (const Child* c : plugin.children("shape")) shape(*c->object);
        // an area emitter declared on its own and referenced by the shape that emits is that shape's light
        const std::set<const Object*> emitting = shapeEmitters(scene);
        for (const Child* c : plugin.children("emitter"))
            if (!emitting.count(c->object.get())) lights_.items.push_back(light(*c->object));
        // objects declared for reference: they join the scene where they are used
        for (const char* tag : {"bsdf", "medium", "texture", "volume"}) plugin.children(tag);
        plugin.finish();
        if (!camera_) plugin.fail("the scene has no <sensor>");
        root_.add("camera", std::move(*camera_));
        root_.add("film", std::move(film_));
        root_.add("materials", std::move(materials_));
        root_.add("media", std::move(media_));
        root_.add("shapes", std::move(shapes_));
        root_.add("lights", std::move(lights_));
        render_.add("max_depth", std::move(maxDepth_));
        root_.add("render", std::move(render_));
        return std::move(root_);
    }

private:
    /// The emitters that the scene's shapes hold, nested or referenced.
    static std::set<const Object*> shapeEmitters(const Object& scene) {
        std::set<const Object*> emitters;
        for (const Child& shape : scene.children)
            if (shape.object && shape.object->tag == "shape")
                for (const Child& c : shape.object->children)
                    if (c.object && c.object->tag == "emitter") emitters.insert(c.object.get());
        return emitters;
    }

    /// Only the path depth is the render's: which estimator renders is spbpm's choice.
    void integrator(const Object& o) {
        Plugin p(o);
        if (std::find(kPathIntegrators.begin(), kPathIntegrators.end(), p.type()) == kPathIntegrators.end())
            unsupported(p, "integrator", "path, volpath, volpathmis, ptracer, direct, moment");
        if (p.type() == "moment") {
            for (const Child* c : p.children("integrator")) integrator(*c->object);
            p.finish();
            return;
        }
        if (p.type() == "direct") {
            maxDepth_ = number(2, p.where());  // the emitters seen, and one bounce
            for (const char* hint : {"emitter_samples", "bsdf_samples", "shading_samples"}) p.integer(hint);
        } else if (auto depth = p.numberValue("max_depth")) {
            maxDepth_ = p.computed("max_depth", number(*depth < 0 ? kUnlimitedDepth : *depth, {}));
        }
        p.integer("rr_depth");  // spbpm's own roulette: it changes the noise, not the expected image
        p.integer("samples_per_pass");
        if (p.boolean("hide_emitters").value_or(false)) p.fail("hide_emitters is not supported");
        p.finish();
    }

    void sensor(const Object& o) {
        Plugin p(o);
        if (p.type() != "perspective") unsupported(p, "sensor", "perspective");
        SceneValue camera = objectMap(p, "perspective");
        auto fov = p.number("fov");
        if (!fov) p.fail("give the field of view as <float name=\"fov\">");
        camera.add("fov", std::move(*fov));
        if (auto axis = p.string("fov_axis")) camera.add("fov_axis", p.computed("fov_axis", text(*axis, {})));
        if (auto m = p.transform("to_world")) camera.add("transform", p.computed("to_world", transformValue(*m, {})));
        camera.add("near_clip", p.number("near_clip").value_or(number(0.01, p.where())));
        camera.add("far_clip", p.number("far_clip").value_or(number(10000, p.where())));
        // a pinhole is in focus everywhere, and nothing in spbpm's scenes moves while the shutter is open
        for (const char* unseen : {"focus_distance", "shutter_open", "shutter_close"}) p.number(unseen);
        for (const char* offset : {"principal_point_offset_x", "principal_point_offset_y"})
            if (p.numberValue(offset).value_or(0) != 0) p.fail(std::string(offset) + " is not supported");
        for (const Child* c : p.children("medium")) camera.add("medium", text(medium(*c->object), c->where));
        auto films = p.children("film");
        film_ = films.empty() ? film(nullptr, p.where()) : film(films.front()->object.get(), p.where());
        for (const Child* c : p.children("sampler")) sampler(*c->object);
        p.finish();
        camera_ = std::move(camera);
    }

    /// An hdrfilm (or, for none, the one Mitsuba's sensor makes: 768 x 576, gaussian).
    static SceneValue film(const Object* o, const SourcePosition& sensor) {
        SceneValue film = SceneValue::map(o ? o->where : sensor);
        film.add("width", number(768, film.where));
        film.add("height", number(576, film.where));
        SceneValue filter = SceneValue::map(film.where);
        filter.add("type", text("gaussian", film.where));
        if (o) {
            Plugin p(*o);
            if (p.type() != "hdrfilm") unsupported(p, "film", "hdrfilm");
            film.label = o->describe();
            if (auto w = p.integer("width")) film.entries[0].value = std::move(*w);
            if (auto h = p.integer("height")) film.entries[1].value = std::move(*h);
            for (const char* format : {"pixel_format", "component_format", "file_format"}) p.string(format);
            if (p.boolean("sample_border").value_or(false)) p.fail("sample_border is not supported");
            if (auto filters = p.children("rfilter"); !filters.empty()) filter = pixelFilter(*filters.front()->object);
            p.finish();
        }
        film.add("rfilter", std::move(filter));
        return film;
    }

    static SceneValue pixelFilter(const Object& o) {
        Plugin p(o);
        if (p.type() != "box" && p.type() != "tent" && p.type() != "gaussian")
            unsupported(p, "reconstruction filter", "box, tent, gaussian");
        SceneValue filter = objectMap(p, p.type());
        addIf(filter, p.type() == "gaussian" ? "stddev" : "radius", p.number(p.type() == "gaussian" ? "stddev" : "radius"));
        p.finish();
        return filter;
    }

    /// A sampler is read for its sample count (the render's iterations), its seed,
    /// and whether it stratifies: `independent` is render.sampler's independent,
    /// Mitsuba's others (stratified, multijitter, orthogonal, ldsampler) its stratified.
    void sampler(const Object& o) {
        Plugin p(o);
        const std::string& type = p.type();
        if (type != "independent" && type != "stratified" && type != "multijitter" && type != "orthogonal" && type != "ldsampler")
            unsupported(p, "sampler", "independent, stratified, multijitter, orthogonal, ldsampler");
        render_.add("sampler", text(type == "independent" ? "independent" : "stratified", p.where()));
        if (auto count = p.integer("sample_count")) render_.add("iterations", std::move(*count));
        if (auto seed = p.integer("seed")) render_.add("seed", std::move(*seed));
        p.acceptAll();
        p.finish();
    }

    /// The material's name in `materials:`, translated once however often it is referenced.
    std::string material(const Object& o) {
        if (auto it = names_.find(&o); it != names_.end()) return it->second;
        SceneValue m = bsdf(o);
        const std::string name = nameFor(o);
        materials_.add(name, std::move(m));
        return name;
    }

    /// A BSDF; Mitsuba's reflect on their front only unless `twosided` wraps them.
    SceneValue bsdf(const Object& o, bool twoSided = false) {
        Plugin p(o);
        SceneValue m;
        if (p.type() == "twosided") {
            auto inner = p.children("bsdf");
            if (inner.size() != 1) p.fail("spbpm supports a twosided with one BSDF (both sides alike)");
            m = bsdf(*inner.front()->object, true);
        } else if (p.type() == "diffuse") {
            m = objectMap(p, "diffuse");
            m.add("reflectance", colourOrTexture(p, "reflectance").value_or(number(0.5, p.where())));
        } else if (p.type() == "dielectric" || p.type() == "thindielectric" || p.type() == "roughdielectric") {
            m = objectMap(p, p.type());
            if (p.type() == "roughdielectric") roughness(p, m);
            m.add("ior", ior(p, "int_ior", "bk7"));
            m.add("ext_ior", ior(p, "ext_ior", "air"));
            for (const char* factor : {"specular_reflectance", "specular_transmittance"}) addIf(m, factor, colourOrTexture(p, factor));
        } else if (p.type() == "conductor" || p.type() == "roughconductor") {
            m = objectMap(p, p.type());
            if (p.type() == "roughconductor") roughness(p, m);
            if (auto name = p.string("material")) m.add("material", p.computed("material", text(*name, {})));
            addIf(m, "eta", colourOrTexture(p, "eta"));
            addIf(m, "k", colourOrTexture(p, "k"));
            addIf(m, "reflectance", colourOrTexture(p, "specular_reflectance"));
        } else if (p.type() == "plastic" || p.type() == "roughplastic") {
            m = objectMap(p, p.type());
            if (p.type() == "roughplastic") roughness(p, m);
            m.add("ior", ior(p, "int_ior", "polypropylene"));
            m.add("ext_ior", ior(p, "ext_ior", "air"));
            for (const char* colour : {"diffuse_reflectance", "specular_reflectance"}) addIf(m, colour, colourOrTexture(p, colour));
            addBoolean(p, m, "nonlinear", "nonlinear");
        } else if (p.type() == "blendbsdf") {
            m = objectMap(p, "blendbsdf");
            addIf(m, "weight", colourOrTexture(p, "weight"));
            const auto inner = p.children("bsdf");
            if (inner.size() != 2) p.fail("a blendbsdf blends two BSDFs");
            SceneValue list = SceneValue::list(p.where());
            for (const Child* c : inner) list.items.push_back(bsdf(*c->object, twoSided));
            m.add("bsdfs", std::move(list));
        } else if (p.type() == "mask") {
            m = objectMap(p, "mask");
            addIf(m, "opacity", colourOrTexture(p, "opacity"));
            const auto inner = p.children("bsdf");
            if (inner.size() != 1) p.fail("a mask holds one BSDF");
            m.add("bsdf", bsdf(*inner.front()->object, twoSided));
        } else if (p.type() == "normalmap") {
            m = objectMap(p, "normalmap");
            auto normals = colourOrTexture(p, "normalmap");
            if (!normals) p.fail("give the normals as <texture name=\"normalmap\">");
            m.add("normalmap", std::move(*normals));
            perturbed(p, m, twoSided);
        } else if (p.type() == "bumpmap") {
            m = objectMap(p, "bumpmap");
            const auto heights = p.children("texture");  // Mitsuba takes its one texture, whatever its name
            if (heights.size() != 1) p.fail("a bumpmap holds one texture, the height");
            m.add("height", texture(*heights.front()->object));
            addIf(m, "scale", p.number("scale"));
            perturbed(p, m, twoSided);
        } else if (p.type() == "principled") {
            m = principled(p, twoSided);
        } else if (p.type() == "null") {
            m = objectMap(p, "null");
        } else {
            unsupported(p, "BSDF", "diffuse, dielectric, thindielectric, roughdielectric, conductor, roughconductor, plastic, roughplastic, "
                                  "principled, blendbsdf, mask, normalmap, bumpmap, twosided, null");
        }
        const bool oneSided = p.type() == "diffuse" || p.type() == "conductor" || p.type() == "roughconductor" || p.type() == "plastic" ||
                              p.type() == "roughplastic" || p.type() == "principled";
        if (!twoSided && oneSided) m.add("one_sided", text("true", p.where()));
        p.finish();
        return m;
    }

    /// What normalmap and bumpmap share: the nested BSDF and the bend's options.
    void perturbed(Plugin& p, SceneValue& m, bool twoSided) {
        const auto inner = p.children("bsdf");
        if (inner.size() != 1) p.fail("a " + p.type() + " holds one BSDF");
        m.add("bsdf", bsdf(*inner.front()->object, twoSided));
        // a twosided around it flips the frame that the map then bends
        if (twoSided) m.add("mirrored_back", text("true", p.where()));
        for (const auto& [mitsuba, spbpm] : {std::pair{"flip_invalid_normals", "flip_invalid_normals"},
                                             std::pair{"use_shadowing_function", "shadow_terminator"}})
            addBoolean(p, m, mitsuba, spbpm);
    }

    /// A colour parameter that Mitsuba also takes as a texture: a nested (or
    /// referenced) <texture name="..."> or a colour.
    std::optional<SceneValue> colourOrTexture(Plugin& p, const std::string& name) {
        const Child* c = namedTexture(p, name);
        return c ? texture(*c->object) : p.colour(name);
    }

    /// The <texture> given as parameter `name`, if one is; an error if the
    /// parameter is given as a value too.
    static const Child* namedTexture(Plugin& p, const std::string& name) {
        const Child* c = p.namedChild("texture", name);
        if (c && p.has(name)) throw SceneError(c->where.location(), p.object().describe(), "'" + name + "' is given twice");
        return c;
    }

    /// The file a plugin names by its required `filename`.
    static SceneValue requiredFile(Plugin& p, const std::string& what) {
        auto file = p.string("filename");
        if (!file) p.fail("give the " + what + " as <string name=\"filename\">");
        return p.computed("filename", text(*file, {}));
    }

    /// Mitsuba's bitmap and checkerboard, with their parameters' names.
    SceneValue texture(const Object& o) {
        Plugin p(o);
        SceneValue t = objectMap(p, p.type());
        if (p.type() == "bitmap") {
            t.add("filename", requiredFile(p, "image"));
            for (const char* name : {"filter_type", "wrap_mode"})
                if (auto v = p.string(name)) t.add(name, p.computed(name, text(*v, {})));
            addBoolean(p, t, "raw", "raw");
            // how Mitsuba stores the texels (fp16 or the variant's floats) and whether
            // Dr.Jit's hardware texture lookups run: the same image to spbpm
            p.boolean("accel");
            if (auto format = p.string("format"); format && *format != "variant" && *format != "fp16")
                p.fail("format must be 'variant' or 'fp16', got '" + *format + "'");
        } else if (p.type() == "checkerboard") {
            for (const char* name : {"color0", "color1"}) addIf(t, name, p.colour(name));
        } else {
            unsupported(p, "texture", "bitmap, checkerboard");
        }
        if (auto m = p.transform("to_uv")) t.add("to_uv", p.computed("to_uv", transformValue(*m, {})));
        p.finish();
        return t;
    }

    /// A rough BSDF's microfacets: Mitsuba's distribution, and alpha or alpha_u
    /// and alpha_v. Mitsuba's sample_visible changes its noise only: spbpm always
    /// samples the visible normals.
    void roughness(Plugin& p, SceneValue& m) {
        if (auto d = p.string("distribution")) m.add("distribution", p.computed("distribution", text(*d, {})));
        // Mitsuba's roughplastic takes an isotropic number only; the others textures too
        const bool plastic = p.type() == "roughplastic";
        for (const char* name : {"alpha", "alpha_u", "alpha_v"}) {
            if (plastic && std::string(name) != "alpha") continue;
            if (const Child* textured = plastic ? nullptr : namedTexture(p, name)) m.add(name, texture(*textured->object));
            addIf(m, name, p.number(name));
        }
        p.boolean("sample_visible");
    }

    /// Mitsuba's principled BSDF, its parameters under their own names.
    SceneValue principled(Plugin& p, bool twoSided) {
        if (twoSided && (p.namedChild("texture", "spec_trans") || p.numberValue("spec_trans").value_or(0) != 0))
            p.fail("a principled that transmits (spec_trans) cannot be inside a twosided (Mitsuba's takes no BSDF that transmits)");
        SceneValue m = objectMap(p, "principled");
        for (const char* name : {"base_color", "roughness", "anisotropic", "metallic", "spec_tint", "sheen", "sheen_tint", "flatness",
                                 "clearcoat", "clearcoat_gloss", "spec_trans"})
            addIf(m, name, colourOrTexture(p, name));
        for (const char* name : {"eta", "specular", "diffuse_reflectance_sampling_rate", "main_specular_sampling_rate",
                                 "clearcoat_sampling_rate"})
            addIf(m, name, p.number(name));
        return m;
    }

    /// An index of refraction: a number or one of Mitsuba's names.
    static SceneValue ior(Plugin& p, const std::string& name, const std::string& fallback) {
        if (p.has(name) && p.typeOf(name) != Parameter::Type::String) return *p.number(name);
        std::string given = p.string(name).value_or(fallback);
        std::transform(given.begin(), given.end(), given.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        auto it = kNamedIors.find(given);
        if (it == kNamedIors.end()) p.fail("'" + given + "' is not one of Mitsuba's named indices of refraction");
        return p.computed(name, number(it->second, {}));
    }

    std::string medium(const Object& o) {
        if (auto it = names_.find(&o); it != names_.end()) return it->second;
        Plugin p(o);
        SceneValue m;
        if (p.type() == "homogeneous") {
            m = objectMap(p, "homogeneous");
            m.add("sigma_t", p.colour("sigma_t").value_or(number(1, p.where())));
        } else if (p.type() == "heterogeneous") {
            const Child* grid = p.namedChild("volume", "sigma_t");
            if (!grid) p.fail("give sigma_t as a <volume type=\"gridvolume\" name=\"sigma_t\"> (a constant one is a homogeneous medium)");
            m = gridVolume(p, *grid->object);
            if (p.namedChild("volume", "albedo")) p.fail("an albedo <volume> is not supported: spbpm's grid media take one albedo");
            p.boolean("has_spectral_extinction");  // how Mitsuba samples distances: the image is the same
        } else {
            unsupported(p, "medium", "homogeneous, heterogeneous");
        }
        m.add("albedo", p.colour("albedo").value_or(number(0.75, p.where())));
        addIf(m, "scale", p.number("scale"));
        p.boolean("sample_emitters");  // a sampling choice
        for (const Child* c : p.children("phase")) m.add("phase", phase(*c->object));
        p.finish();
        const std::string name = nameFor(o);
        media_.add(name, std::move(m));
        return name;
    }

    /// Mitsuba's gridvolume as the medium's extinction: a .vol file's cells in the
    /// unit cube its to_world places, trilinear and clamped at the edges (the only
    /// filter and wrap spbpm reads); or, spbpm's extension, an OpenVDB file (.vdb),
    /// spbpm's vdb medium, its float grid `grid` placed by its own transform, then to_world.
    static SceneValue gridVolume(const Plugin& medium, const Object& o) {
        Plugin p(o);
        if (p.type() != "gridvolume") unsupported(p, "volume", "gridvolume");
        SceneValue file = requiredFile(p, "grid");
        const bool vdb = file.text.size() >= 4 && file.text.compare(file.text.size() - 4, 4, ".vdb") == 0;
        SceneValue m = objectMap(medium, vdb ? "vdb" : "vol");
        m.add("file", std::move(file));
        if (auto filter = p.string("filter_type"); filter && (*filter != "trilinear" || vdb))
            p.fail("filter_type '" + *filter + "' is not supported (spbpm interpolates grids trilinearly)");
        if (auto wrap = p.string("wrap_mode"); wrap && (*wrap != "clamp" || vdb))
            p.fail("wrap_mode '" + *wrap + "' is not supported (spbpm clamps .vol grids at their edges; a .vdb grid is zero outside its active voxels)");
        if (vdb) {
            if (auto name = p.string("grid")) m.add("grid", p.computed("grid", text(*name, {})));
            if (p.boolean("use_grid_bbox")) p.fail("use_grid_bbox is for .vol files: a .vdb grid is placed by its own transform, then to_world");
        } else {
            addBoolean(p, m, "use_grid_bbox", "use_grid_bbox");
        }
        if (auto toWorld = p.transform("to_world")) m.add("transform", p.computed("to_world", transformValue(*toWorld, {})));
        p.boolean("raw");    // a single channel is read raw either way
        p.boolean("accel");  // Dr.Jit's hardware lookups
        p.number("max_value");  // Mitsuba's majorant: spbpm bounds the grid itself
        p.finish();
        return m;
    }

    static SceneValue phase(const Object& o) {
        Plugin p(o);
        SceneValue m;
        if (p.type() == "isotropic") {
            m = objectMap(p, "isotropic");
        } else if (p.type() == "hg") {
            m = objectMap(p, "hg");
            m.add("g", p.number("g").value_or(number(0.8, p.where())));
        } else {
            unsupported(p, "phase function", "isotropic, hg");
        }
        p.finish();
        return m;
    }

    /// A shape, placed by `outer` after its own to_world when an instance places it.
    void shape(const Object& o, const std::optional<Transform>& outer = std::nullopt) {
        Plugin p(o);
        if (p.type() == "shapegroup") {  // its shapes render where instances place them
            if (!outer) p.acceptAll();
            else p.fail("a shapegroup in a shapegroup is not supported");
            p.children("shape");
            p.finish();
            return;
        }
        if (p.type() == "instance") {
            instance(p, outer);
            return;
        }
        SceneValue s = objectMap(p, p.type());
        if (!o.id.empty()) s.add("name", text(o.id, p.where()));
        if (p.type() == "sphere") {
            if (auto c = p.vector("center")) s.add("center", p.computed("center", tripleValue(*c, {}, "")));
            addIf(s, "radius", p.number("radius"));
        } else if (p.type() == "cylinder") {
            for (const char* end : {"p0", "p1"})
                if (auto v = p.vector(end)) s.add(end, p.computed(end, tripleValue(*v, {}, "")));
            addIf(s, "radius", p.number("radius"));
        } else if (p.type() == "obj" || p.type() == "ply" || p.type() == "serialized") {
            s.add("file", requiredFile(p, "mesh"));
            if (p.type() == "serialized") addIf(s, "shape_index", p.integer("shape_index"));
            s.add(p.boolean("face_normals").value_or(false) ? "face_normals" : "compute_normals", text("true", p.where()));
            if (p.type() == "obj") {
                addBoolean(p, s, "flip_tex_coords", "flip_tex_coords");
            }
        } else if (p.type() != "rectangle" && p.type() != "cube" && p.type() != "disk") {
            unsupported(p, "shape", "rectangle, cube, disk, sphere, cylinder, obj, ply, serialized, shapegroup, instance");
        }
        auto toWorld = p.transform("to_world");
        if (outer) toWorld = *outer * toWorld.value_or(Transform());
        if (toWorld) s.add("transform", p.computed("to_world", transformValue(*toWorld, {})));
        if (p.boolean("flip_normals").value_or(false)) s.add("flip_normals", text("true", p.where()));
        auto bsdfs = p.children("bsdf"), emitters = p.children("emitter");
        if (outer && !emitters.empty()) p.fail("an instanced shape cannot emit (as in Mitsuba)");
        for (const Child* c : bsdfs) s.add("material", text(material(*c->object), c->where));
        if (bsdfs.empty()) s.add("material", text(defaultMaterial(!emitters.empty()), p.where()));
        for (const Child* c : emitters) s.add("emission", areaRadiance(*c->object));
        for (const Child* c : p.children("medium")) {
            if (c->name != "interior" && c->name != "exterior")
                throw SceneError(c->where.location(), o.describe(), "a shape's medium is named 'interior' or 'exterior'");
            s.add(c->name, text(medium(*c->object), c->where));
        }
        p.finish();
        shapes_.items.push_back(std::move(s));
    }

    /// Each shape of the referenced shapegroup, placed by the instance's to_world
    /// (spbpm copies the geometry: memory grows with the instances).
    void instance(Plugin& p, const std::optional<Transform>& outer) {
        if (outer) p.fail("an instance in a shapegroup is not supported");
        const Transform toWorld = p.transform("to_world").value_or(Transform());
        auto groups = p.children("shape");
        if (groups.size() != 1 || groups.front()->object->type != "shapegroup")
            p.fail("an instance references one shapegroup");
        for (const Child& c : groups.front()->object->children)
            if (c.object->tag == "shape") shape(*c.object, toWorld);
        p.finish();
    }

    /// An area emitter's radiance: a colour, or a texture over the shape's uv.
    SceneValue areaRadiance(const Object& o) {
        Plugin p(o);
        if (p.type() != "area") p.fail("a shape emits through an 'area' emitter");
        if (const Child* t = namedTexture(p, "radiance")) {
            SceneValue radiance = texture(*t->object);
            p.finish();
            return radiance;
        }
        auto radiance = p.emittedColour("radiance");
        if (!radiance) p.fail("give the radiance as <rgb name=\"radiance\"> or a <texture name=\"radiance\">");
        p.finish();
        return std::move(*radiance);
    }

    static SceneValue light(const Object& o) {
        Plugin p(o);
        const Transform toWorld = p.transform("to_world").value_or(Transform());
        SceneValue l = objectMap(p, p.type());
        if (p.type() == "point") {
            Vec3 position = p.vector("position").value_or(toWorld.point({0, 0, 0}));
            l.add("position", p.computed("position", tripleValue(position, {}, "")));
            addIf(l, "intensity", p.emittedColour("intensity"));
        } else if (p.type() == "spot") {
            l.add("position", p.computed("to_world", tripleValue(toWorld.point({0, 0, 0}), {}, "")));
            l.add("target", p.computed("to_world", tripleValue(toWorld.point({0, 0, 1}), {}, "")));
            addIf(l, "intensity", p.emittedColour("intensity"));
            addIf(l, "cutoff_angle", p.number("cutoff_angle"));
            addIf(l, "beam_width", p.number("beam_width"));
        } else if (p.type() == "directional") {
            Vec3 direction = p.vector("direction").value_or(toWorld.vector({0, 0, 1}));
            l.add("direction", p.computed("direction", tripleValue(direction, {}, "")));
            addIf(l, "irradiance", p.emittedColour("irradiance"));
        } else if (p.type() == "constant") {
            addIf(l, "radiance", p.emittedColour("radiance"));
        } else if (p.type() == "envmap") {
            l.add("filename", requiredFile(p, "map"));
            addIf(l, "scale", p.number("scale"));
            if (!toWorld.isIdentity()) l.add("transform", p.computed("to_world", transformValue(toWorld, {})));
            p.boolean("mis_compensation");  // how Mitsuba samples the map: the image is the same
        } else if (p.type() == "area") {
            p.fail("an area emitter goes inside the <shape> that emits");
        } else {
            unsupported(p, "emitter", "area, point, spot, directional, constant, envmap");
        }
        p.finish();
        return l;
    }

    /// A shape without a BSDF takes Mitsuba's default: a one-sided diffuse of
    /// reflectance 0.5, or 0 for a shape that emits (lights do not reflect).
    std::string defaultMaterial(bool emits) {
        const std::string name = emits ? "Mitsuba's default BSDF of emitters" : "Mitsuba's default BSDF";
        if (!materials_.find(name)) {
            SceneValue m = SceneValue::map(materials_.where);
            m.add("type", text("diffuse", m.where));
            m.add("reflectance", number(emits ? 0 : 0.5, m.where));
            m.add("one_sided", text("true", m.where));
            materials_.add(name, std::move(m));
        }
        return name;
    }

    /// The object's id, or where it is written; unique among the names given.
    std::string nameFor(const Object& o) {
        const std::string base = o.id.empty() ? o.tag + " at line " + std::to_string(o.where.line) : o.id;
        std::string name = base;
        for (int k = 2; taken_.count(name); ++k) name = base + " (" + std::to_string(k) + ")";
        taken_.insert(name);
        names_[&o] = name;
        return name;
    }

    SceneValue root_, materials_, media_, shapes_, lights_, render_, film_, maxDepth_;
    std::optional<SceneValue> camera_;
    std::map<const Object*, std::string> names_;
    std::set<std::string> taken_;
};

}  // namespace

SceneValue translate(const Object& scene) { return Translator().run(scene); }

}  // namespace spbpm::mitsuba
