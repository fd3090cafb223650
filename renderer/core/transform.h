// Affine transforms as 4x4 matrices, composed like Mitsuba's
// T().translate(a).rotate(axis, angle).scale(s): M = M1 * M2 * ... * Mn,
// so the rightmost operation acts on a point first.
#pragma once
#include <array>
#include <optional>
#include "core/vector.h"

namespace spbpm {

class Transform {
public:
    using Matrix = std::array<std::array<double, 4>, 4>;

    Transform();  // identity
    explicit Transform(const Matrix& m);

    static Transform translate(Vec3 t);
    static Transform scale(Vec3 s);
    /// Right-handed rotation by angleDegrees around axis (counter-clockwise looking
    /// down the axis towards the origin).
    static Transform rotate(Vec3 axis, double angleDegrees);
    /// Camera-to-world as Mitsuba's look_at: local +z looks from origin to target,
    /// local +x is the image's left, up x normalize(target - origin), and local +y
    /// is up projected.
    static Transform lookAt(Vec3 origin, Vec3 target, Vec3 up);

    Transform operator*(const Transform& rhs) const;
    Transform inverse() const;

    Vec3 point(Vec3 p) const;
    Vec3 vector(Vec3 v) const;
    /// Normals transform by the inverse transpose.
    Vec3 normal(Vec3 n) const;

    const Matrix& matrix() const { return m_; }
    bool isIdentity() const;
    /// The scale of a similarity (rotations, mirrors, translations and one uniform
    /// scale: axes of equal length, pairwise orthogonal, to 1e-5); none otherwise.
    std::optional<float> similarityScale() const;
    /// Determinant of the linear part: negative when the transform mirrors.
    double determinant3() const;

private:
    Matrix m_;
    Matrix inv_;
};

}  // namespace spbpm
