// The perspective camera of the spec: pixel (0, 0) is the top-left pixel, the
// image's right is normalize(target - origin) x up, and each camera sample is
// uniform within its pixel (a box filter). Its `transform` is Mitsuba's to_world:
// the camera looks down local +z with local +x to the image's left.
#pragma once
#include "core/transform.h"
#include "geometry/geometry.h"

namespace spbpm {

class SceneNode;

class Camera {
public:
    Camera() = default;
    Camera(const Transform& cameraToWorld, float fovDegrees, char fovAxis, int width, int height,
           float nearClip = 0, float farClip = INFINITY);
    /// Reads everything but `medium`, which the scene resolves (read it first).
    static Camera create(const SceneNode& node, int width, int height);

    /// The ray through film position (x, y) in pixels, (0, 0) the top-left corner,
    /// between the clip planes (at camera-space depths nearClip and farClip).
    Ray generateRay(float x, float y) const;
    Vec3 position() const { return origin_; }
    /// The angle one pixel subtends at the image centre, in radians: the footprint
    /// of a pixel at distance d is about d * pixelAngle().
    float pixelAngle() const { return pixelAngle_; }

private:
    Transform toWorld_;
    Vec3 origin_;
    float tanHalfX_ = 1, tanHalfY_ = 1;
    float invWidth_ = 1, invHeight_ = 1;
    float pixelAngle_ = 0;
    float nearClip_ = 0, farClip_ = INFINITY;
};

}  // namespace spbpm
