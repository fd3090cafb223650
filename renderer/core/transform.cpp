#include "core/transform.h"
#include <cmath>
#include <stdexcept>

namespace spbpm {
namespace {

using Matrix = Transform::Matrix;

Matrix identity() {
    Matrix m{};
    for (int i = 0; i < 4; ++i) m[i][i] = 1.0;
    return m;
}

Matrix multiply(const Matrix& a, const Matrix& b) {
    Matrix r{};
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            for (int k = 0; k < 4; ++k) r[i][j] += a[i][k] * b[k][j];
    return r;
}

/// Gauss-Jordan elimination with partial pivoting; throws for a singular matrix.
Matrix invert(Matrix a) {
    Matrix inv = identity();
    for (int c = 0; c < 4; ++c) {
        int pivot = c;
        for (int r = c + 1; r < 4; ++r)
            if (std::abs(a[r][c]) > std::abs(a[pivot][c])) pivot = r;
        if (std::abs(a[pivot][c]) < 1e-300) throw std::invalid_argument("the transform is singular");
        std::swap(a[c], a[pivot]);
        std::swap(inv[c], inv[pivot]);
        double d = 1.0 / a[c][c];
        for (int j = 0; j < 4; ++j) { a[c][j] *= d; inv[c][j] *= d; }
        for (int r = 0; r < 4; ++r) {
            if (r == c) continue;
            double f = a[r][c];
            for (int j = 0; j < 4; ++j) { a[r][j] -= f * a[c][j]; inv[r][j] -= f * inv[c][j]; }
        }
    }
    return inv;
}

}  // namespace

Transform::Transform() : m_(identity()), inv_(identity()) {}
Transform::Transform(const Matrix& m) : m_(m), inv_(invert(m)) {}

Transform Transform::translate(Vec3 t) {
    Matrix m = identity();
    m[0][3] = t.x; m[1][3] = t.y; m[2][3] = t.z;
    return Transform(m);
}

Transform Transform::scale(Vec3 s) {
    Matrix m = identity();
    m[0][0] = s.x; m[1][1] = s.y; m[2][2] = s.z;
    return Transform(m);
}

Transform Transform::rotate(Vec3 axis, double angleDegrees) {
    double len = std::sqrt(double(axis.x) * axis.x + double(axis.y) * axis.y + double(axis.z) * axis.z);
    if (len == 0) throw std::invalid_argument("the rotation axis is zero");
    double x = axis.x / len, y = axis.y / len, z = axis.z / len;
    double a = angleDegrees * M_PI / 180.0, c = std::cos(a), s = std::sin(a), t = 1 - c;
    Matrix m = identity();  // Rodrigues' rotation formula
    m[0][0] = t * x * x + c;     m[0][1] = t * x * y - s * z; m[0][2] = t * x * z + s * y;
    m[1][0] = t * x * y + s * z; m[1][1] = t * y * y + c;     m[1][2] = t * y * z - s * x;
    m[2][0] = t * x * z - s * y; m[2][1] = t * y * z + s * x; m[2][2] = t * z * z + c;
    return Transform(m);
}

Transform Transform::lookAt(Vec3 origin, Vec3 target, Vec3 up) {
    Vec3 dir = target - origin;
    if (lengthSquared(dir) == 0) throw std::invalid_argument("look_at origin and target coincide");
    dir = normalize(dir);
    Vec3 left = cross(up, dir);
    if (lengthSquared(left) == 0) throw std::invalid_argument("look_at up is parallel to the view direction");
    left = normalize(left);
    Vec3 newUp = cross(dir, left);
    // Columns: local x = left, y = up, z = forward.
    Matrix m = identity();
    for (int i = 0; i < 3; ++i) {
        m[i][0] = left[i];
        m[i][1] = newUp[i];
        m[i][2] = dir[i];
        m[i][3] = origin[i];
    }
    return Transform(m);
}

Transform Transform::operator*(const Transform& rhs) const { return Transform(multiply(m_, rhs.m_)); }

Transform Transform::inverse() const {
    Transform t;
    t.m_ = inv_;
    t.inv_ = m_;
    return t;
}

Vec3 Transform::point(Vec3 p) const {
    double r[3];
    for (int i = 0; i < 3; ++i) r[i] = m_[i][0] * p.x + m_[i][1] * p.y + m_[i][2] * p.z + m_[i][3];
    return {float(r[0]), float(r[1]), float(r[2])};
}

Vec3 Transform::vector(Vec3 v) const {
    double r[3];
    for (int i = 0; i < 3; ++i) r[i] = m_[i][0] * v.x + m_[i][1] * v.y + m_[i][2] * v.z;
    return {float(r[0]), float(r[1]), float(r[2])};
}

Vec3 Transform::normal(Vec3 n) const {
    double r[3];
    for (int i = 0; i < 3; ++i) r[i] = inv_[0][i] * n.x + inv_[1][i] * n.y + inv_[2][i] * n.z;
    return {float(r[0]), float(r[1]), float(r[2])};
}

bool Transform::isIdentity() const { return m_ == identity(); }

std::optional<float> Transform::similarityScale() const {
    const Vec3 axes[3] = {vector({1, 0, 0}), vector({0, 1, 0}), vector({0, 0, 1})};
    const float scale = length(axes[0]);
    for (int i = 0; i < 3; ++i)
        if (std::abs(length(axes[i]) - scale) > 1e-5f * scale || std::abs(dot(axes[i], axes[(i + 1) % 3])) > 1e-5f * scale * scale)
            return std::nullopt;
    return scale;
}

double Transform::determinant3() const {
    return m_[0][0] * (m_[1][1] * m_[2][2] - m_[1][2] * m_[2][1]) -
           m_[0][1] * (m_[1][0] * m_[2][2] - m_[1][2] * m_[2][0]) +
           m_[0][2] * (m_[1][0] * m_[2][1] - m_[1][1] * m_[2][0]);
}

}  // namespace spbpm
