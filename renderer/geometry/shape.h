// A shape of the scene: its geometry in world space, what it is made of, and
// whether it emits. Rectangles, cubes, disks and OBJ meshes become triangle
// meshes; spheres stay exact.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>
#include "core/distribution.h"
#include "core/rgb.h"
#include "core/transform.h"
#include "core/vector.h"

namespace spbpm {

class Material;
class Medium;
class Texture;
class AreaLight;
class SceneNode;

struct TriangleMesh {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;       // per vertex, optional: they shade, the winding decides the front
    std::vector<Vec2> uvs;           // per vertex, optional: texture coordinates; without them a
                                     // hit's uv is its barycentrics (b1, b2), as in Mitsuba
    std::vector<uint32_t> indices;   // three per triangle, counter-clockwise seen from the front
    size_t triangleCount() const { return indices.size() / 3; }
    /// Corner k (0, 1, 2) of a triangle.
    Vec3 corner(size_t triangle, int k) const { return positions[indices[3 * triangle + k]]; }
    /// The front becomes the back: the winding reverses and the normals turn.
    void flip();
    /// The texture coordinates at barycentrics (u, v) of a triangle, the point
    /// (1 - u - v) a + u b + v c: its vertices' interpolated, or (u, v) without them.
    Vec2 uvAt(size_t triangle, float u, float v) const;
};

struct Sphere {
    Vec3 center;
    float radius = 1;
};

/// How a hit's texture coordinates follow from its position where they are not
/// a mesh's own: Mitsuba's parameterizations of its analytic shapes, in the
/// shape's object space (disk: (r, phi / 2 pi); cylinder: (phi / 2 pi, z) along
/// its axis; sphere: (phi / 2 pi, theta / pi)), phi in [0, 2 pi) from object x.
enum class UvMap { Mesh, Disk, Cylinder, Sphere };

/// A point drawn on a shape's surface, with its front normal and texture coordinates.
struct SurfacePoint {
    Vec3 p, n;
    Vec2 uv;
};

struct Shape {
    std::string name;  // for messages
    std::variant<TriangleMesh, Sphere> geometry;
    UvMap uvMap = UvMap::Mesh;
    Transform worldToObject, objectToWorld;  // for the analytic uv maps
    const Material* material = nullptr;
    /// Its material is `null`: no surface at all, only a medium boundary. Rays,
    /// shadow rays included, pass through it without a bounce.
    bool isNullSurface = false;
    Rgb emission;            // radiance leaving the front side (both with twoSided); of a texture, its mean
    std::shared_ptr<const Texture> emissionTexture;  // the radiance over the texture coordinates, or nullptr: emission
    bool twoSided = false;
    const AreaLight* light = nullptr;  // set when emission is non-zero
    // A shape that names a medium on either side is a medium boundary: the front
    // normal points into the exterior. nullptr is vacuum.
    const Medium* interior = nullptr;
    const Medium* exterior = nullptr;
    bool isMediumBoundary = false;

    bool isEmitter() const { return !emission.isBlack(); }
    /// The texture coordinates of point p of an analytic uv map (not UvMap::Mesh),
    /// and the surface's derivatives along u and v there (world space, Mitsuba's
    /// dp_du and dp_dv; 0 where they are singular).
    struct Parameters {
        Vec2 uv;
        Vec3 dpdu, dpdv;
    };
    Parameters analyticParameters(Vec3 p) const;
    Bounds3 bounds() const;
    double area() const;
    /// The step that leaves any point of this shape's surface (see offsetOrigin).
    float offsetScale() const { return offsetScale_; }
    /// Uniform by area: pdf = 1 / area().
    SurfacePoint sampleArea(Vec2 u, float uPrimitive) const;
    /// Prepares area sampling (the triangle distribution) and the offset scale;
    /// call once the geometry is final.
    void prepareSampling();

private:
    Distribution1D triangleAreas_;
    float offsetScale_ = 0;
};

using ShapeFactory = void (*)(const SceneNode& node, Shape& shape);
/// The registry of shape `type:` names: nullptr for an unknown type. A factory
/// reads its own keys and sets shape.geometry in world space.
ShapeFactory findShapeFactory(const std::string& type);

}  // namespace spbpm
