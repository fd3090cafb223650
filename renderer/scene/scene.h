// Everything a render needs, built from a scene file: camera and film, the
// materials, shapes and their Embree geometry, the lights and their sampler,
// the media, and the file's `render:` block as it was written (the integrators
// read their settings from it: integrators/render_settings.h).
#pragma once
#include <memory>
#include <string>
#include <vector>
#include "geometry/geometry.h"
#include "geometry/shape.h"
#include "lights/area_light.h"
#include "lights/infinite_lights.h"
#include "lights/light_sampler.h"
#include "lights/medium_light.h"
#include "materials/material.h"
#include "media/medium.h"
#include "core/random.h"
#include "scene/camera.h"
#include "scene/pixel_filter.h"
#include "scene/scene_file.h"

namespace spbpm {

class SceneNode;

struct Film {
    int width = 256, height = 256;
    PixelFilter filter;  // prepared for this size
    int pixelCount() const { return width * height; }
};

/// A camera ray and the weight its pixel filter gives it.
struct CameraSample {
    Ray ray;
    float weight = 1;
};

class Scene {
public:
    /// Loads and validates a scene file (YAML, or Mitsuba XML with its defines);
    /// throws SceneError naming file, line and key.
    static std::unique_ptr<Scene> load(const std::string& path, const SceneDefines& defines = {});
    /// The same from text (tests); fileName decides the format and is used in
    /// messages and for relative paths.
    static std::unique_ptr<Scene> fromText(const std::string& text, const std::string& fileName,
                                           const SceneDefines& defines = {});

    /// The scene file (and a Mitsuba scene's includes and spectra), then every
    /// file it names (meshes, textures, grids), as absolute paths: what the
    /// render's provenance hashes.
    std::vector<std::string> files;
    Film film;
    Camera camera;
    std::shared_ptr<const SceneNode> renderBlock;  // the `render:` mapping; null when the file has none
    std::vector<std::unique_ptr<Material>> materials;
    std::vector<Shape> shapes;
    std::vector<std::unique_ptr<Light>> lights;  // area lights included
    /// The environments among the lights (radiance seen by escaping rays).
    std::vector<const EnvironmentLight*> environments;
    LightSampler lightSampler;
    std::unique_ptr<Geometry> geometry;
    SceneSphere sphere;
    std::vector<std::unique_ptr<Medium>> media;
    const Medium* cameraMedium = nullptr;  // the camera's `medium`; nullptr is vacuum

    bool hasMedia() const { return !media.empty(); }
    /// A camera sample of `pixel` (row-major), its film position drawn from the
    /// pixel filter by rng's next pair (x, then y).
    CameraSample cameraSample(uint32_t pixel, Rng& rng) const {
        const PixelFilter::Sample s = film.filter.sample(int(pixel % uint32_t(film.width)), int(pixel / uint32_t(film.width)), rng.uniform2D());
        return {camera.generateRay(s.x, s.y), s.weight};
    }
    /// The medium that contains p, by casting a ray from p to the first medium
    /// boundary and reading which side of it p is on.
    const Medium* mediumAt(Vec3 p) const;
    /// The medium a forward ray from `light` starts in: the sample's own (an
    /// emitter that is a boundary), else the light's, located again for this
    /// ray where the light's medium varies. None: the sample emits nothing (a
    /// point of an emitting medium's grid outside the shapes that it fills).
    std::optional<const Medium*> emissionMedium(const Light& light, const EmissionSample& e) const {
        if (const Medium* emitting = light.emittingMedium()) {
            if (mediumAt(e.o) != emitting) return std::nullopt;
            return emitting;
        }
        if (e.medium) return *e.medium;
        return light.mediumVaries ? mediumAt(e.o) : light.medium;
    }
    /// The light of an emitting medium (nullptr for one that emits nothing).
    const MediumLight* lightOf(const Medium* medium) const {
        for (const auto& [m, light] : mediumLights_)
            if (m == medium) return light;
        return nullptr;
    }
    /// The medium a ray is in after leaving `hit` in `direction` from `current`: a
    /// medium boundary switches to the side the ray enters, any other surface keeps
    /// `current`. Where boundaries touch (coincident faces), one crossing is
    /// several: entering a shape wins over leaving another.
    const Medium* mediumAcross(const SurfaceHit& hit, Vec3 direction, const Medium* current) const {
        return hit.shape->isMediumBoundary ? mediumBeyondBoundary(hit, direction) : current;
    }

private:
    std::vector<std::pair<const Medium*, const MediumLight*>> mediumLights_;

    Scene() = default;
    const Medium* mediumBeyondBoundary(const SurfaceHit& hit, Vec3 direction) const;
    static std::unique_ptr<Scene> build(const SceneNode& root);
    void finalize();
};

}  // namespace spbpm
