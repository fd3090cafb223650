#include "scene/camera.h"
#include <cmath>
#include "core/scene_node.h"

namespace spbpm {

Camera::Camera(const Transform& cameraToWorld, float fovDegrees, char fovAxis, int width, int height,
               float nearClip, float farClip)
    : toWorld_(cameraToWorld), origin_(cameraToWorld.point({0, 0, 0})),
      invWidth_(1.0f / width), invHeight_(1.0f / height), nearClip_(nearClip), farClip_(farClip) {
    float tanHalf = std::tan(fovDegrees * float(M_PI) / 360);
    float aspect = float(width) / float(height);
    bool alongX = fovAxis == 'x' || (fovAxis == 's' && width <= height) || (fovAxis == 'l' && width >= height);
    tanHalfX_ = alongX ? tanHalf : tanHalf * aspect;
    tanHalfY_ = alongX ? tanHalf / aspect : tanHalf;
    pixelAngle_ = 2 * tanHalfX_ / float(width);
}

// Keys of the `perspective` camera:
// | key            | default     | range                 | meaning                                        |
// |----------------|-------------|-----------------------|------------------------------------------------|
// | type           | perspective | perspective           | the only camera type                           |
// | fov            | 39.3077     | [0.001, 179.9]        | full field of view in degrees, along fov_axis  |
// | fov_axis       | x           | x, y, smaller, larger | the film side fov spans                        |
// | look_at        | none        |                       | places the camera: origin, target, up          |
// | look_at.origin | required    |                       | the camera's position                          |
// | look_at.target | required    | not origin            | the point it looks at                          |
// | look_at.up     | [0, 1, 0]   | not along the view    | the image's up                                 |
// | transform      | identity    |                       | extension: camera to world, instead of look_at |
// | near_clip      | 0           | [0, far_clip)         | extension: nothing nearer (camera-space depth) |
// | far_clip       | inf         | (near_clip, inf]      | extension: nothing farther                     |
// | medium         | vacuum      | a medium's name       | the medium it sits in                          |
// `medium` is read by Scene::build (scene_loader.cpp), which holds the media
// (scripts/check_scene_keys.py's EXTRA_READERS says so).
Camera Camera::create(const SceneNode& node, int width, int height) {
    std::string type = node.getString("type", "perspective");
    if (type != "perspective") node.failAt("type", "unknown camera type '" + type + "' (perspective)");
    auto fov = float(node.getNumberIn("fov", 39.3077, 1e-3, 179.9));
    std::string axis = node.getString("fov_axis", "x");
    char axisCode;
    if (axis == "x") axisCode = 'x';
    else if (axis == "y") axisCode = 'y';
    else if (axis == "smaller") axisCode = 's';
    else if (axis == "larger") axisCode = 'l';
    else node.failAt("fov_axis", "must be x, y, smaller or larger, got '" + axis + "'");

    Transform toWorld;
    if (auto lookAt = node.optionalChild("look_at")) {
        Vec3 origin = lookAt->getVec3("origin"), target = lookAt->getVec3("target"), up = lookAt->getVec3("up", {0, 1, 0});
        lookAt->finish();
        try {
            toWorld = Transform::lookAt(origin, target, up);
        } catch (const std::invalid_argument& e) {
            lookAt->fail(e.what());
        }
    } else {
        toWorld = node.getTransform("transform");
    }
    const auto nearClip = float(node.getNumberIn("near_clip", 0, 0, INFINITY));
    const auto farClip = float(node.getNumberIn("far_clip", INFINITY, 0, INFINITY));
    if (farClip <= nearClip) node.failAt("far_clip", "must lie beyond near_clip");
    node.finish();
    return Camera(toWorld, fov, axisCode, width, height, nearClip, farClip);
}

Ray Camera::generateRay(float x, float y) const {
    // Mitsuba's camera frame: +x left, +y up, +z forward
    Vec3 local{(1 - 2 * x * invWidth_) * tanHalfX_, (1 - 2 * y * invHeight_) * tanHalfY_, 1};
    // local has depth 1: depth z lies at distance z |local| along the ray
    const Vec3 d = normalize(toWorld_.vector(local));
    const float perDepth = length(local);
    return Ray{origin_ + d * (nearClip_ * perDepth), d, (farClip_ - nearClip_) * perDepth};
}

}  // namespace spbpm
