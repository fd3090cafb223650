// An orthonormal frame around a normal: local z is the normal.
#pragma once
#include "core/vector.h"

namespace spbpm {

struct Frame {
    Vec3 s, t, n;

    Frame() = default;
    /// Duff et al. 2017, "Building an Orthonormal Basis, Revisited": branchless and
    /// continuous except at n.z = -1, where it stays orthonormal.
    explicit Frame(Vec3 normal) : n(normal) {
        float sign = std::copysign(1.0f, n.z);
        float a = -1.0f / (sign + n.z);
        float b = n.x * n.y * a;
        s = {1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
        t = {b, sign + n.y * n.y * a, -n.y};
    }

    Vec3 toLocal(Vec3 v) const { return {dot(v, s), dot(v, t), dot(v, n)}; }
    Vec3 toWorld(Vec3 v) const { return s * v.x + t * v.y + n * v.z; }
};

}  // namespace spbpm
