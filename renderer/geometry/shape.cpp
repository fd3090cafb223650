#include "geometry/shape.h"
#include <algorithm>
#include <cmath>
#include "core/warp.h"
#include "geometry/surface_hit.h"

namespace spbpm {
namespace {

double triangleArea(const TriangleMesh& m, size_t i) {
    Vec3 a = m.positions[m.indices[3 * i]], b = m.positions[m.indices[3 * i + 1]],
         c = m.positions[m.indices[3 * i + 2]];
    return 0.5 * double(length(cross(b - a, c - a)));
}

template <typename... F>
struct Overloaded : F... { using F::operator()...; };
template <class... F>
Overloaded(F...) -> Overloaded<F...>;  // (clang 14 does not deduce aggregates yet)

}  // namespace

void TriangleMesh::flip() {
    for (size_t i = 0; i < indices.size(); i += 3) std::swap(indices[i + 1], indices[i + 2]);
    for (Vec3& n : normals) n = -n;
}

Shape::Parameters Shape::analyticParameters(Vec3 p) const {
    const Vec3 local = worldToObject.point(p);
    double phi = std::atan2(double(local.y), double(local.x));
    if (phi < 0) phi += 2 * M_PI;
    const auto turn = float(phi / (2 * M_PI));
    const float radial = std::sqrt(local.x * local.x + local.y * local.y);
    // d/dphi of the point, around the axis; d/du is 2 pi of it where u = phi / 2 pi
    const Vec3 around = objectToWorld.vector(Vec3{-local.y, local.x, 0}) * float(2 * M_PI);
    const Vec3 outward = radial > 0 ? Vec3{local.x, local.y, 0} / radial : Vec3{};
    switch (uvMap) {
        case UvMap::Disk: return {{radial, turn}, objectToWorld.vector(outward), around};  // u = r, v = phi / 2 pi
        case UvMap::Cylinder: return {{turn, local.z}, around, objectToWorld.vector(Vec3{0, 0, 1})};  // v = z
        case UvMap::Sphere: {  // v = theta / pi: d/dtheta = (z cos phi, z sin phi, -r sin theta) times pi
            const Vec3 down = outward * local.z - Vec3{0, 0, radial};
            return {{turn, float(std::acos(std::clamp(double(local.z) / length(local), -1.0, 1.0)) / M_PI)}, around,
                    radial > 0 ? objectToWorld.vector(down) * float(M_PI) : Vec3{}};
        }
        case UvMap::Mesh: break;
    }
    return {};
}

Bounds3 Shape::bounds() const {
    Bounds3 b;
    std::visit(Overloaded{
                   [&](const TriangleMesh& m) { for (Vec3 p : m.positions) b.extend(p); },
                   [&](const Sphere& s) { b.extend(s.center - Vec3(s.radius)); b.extend(s.center + Vec3(s.radius)); },
               },
               geometry);
    return b;
}

double Shape::area() const {
    return std::visit(Overloaded{
                          [&](const TriangleMesh&) { return triangleAreas_.total(); },
                          [&](const Sphere& s) { return 4 * M_PI * double(s.radius) * s.radius; },
                      },
                      geometry);
}

void Shape::prepareSampling() {
    Bounds3 b = bounds();
    offsetScale_ = kRelativeOffset * std::max(magnitude(b.lower), magnitude(b.upper));
    if (auto* m = std::get_if<TriangleMesh>(&geometry)) {
        std::vector<double> areas(m->triangleCount());
        for (size_t i = 0; i < areas.size(); ++i) areas[i] = triangleArea(*m, i);
        triangleAreas_ = Distribution1D(areas);
    }
}

Vec2 TriangleMesh::uvAt(size_t triangle, float u, float v) const {
    if (uvs.empty()) return {u, v};
    const Vec2 ta = uvs[indices[3 * triangle]], tb = uvs[indices[3 * triangle + 1]], tc = uvs[indices[3 * triangle + 2]];
    return {ta.x * (1 - u - v) + tb.x * u + tc.x * v, ta.y * (1 - u - v) + tb.y * u + tc.y * v};
}

SurfacePoint Shape::sampleArea(Vec2 u, float uPrimitive) const {
    if (const auto* s = std::get_if<Sphere>(&geometry)) {
        Vec3 n = sampleUniformSphere(u);
        const Vec3 p = s->center + n * s->radius;
        return {p, n, analyticParameters(p).uv};
    }
    const auto& m = std::get<TriangleMesh>(geometry);
    size_t i = triangleAreas_.sample(uPrimitive);
    Vec3 a = m.positions[m.indices[3 * i]], b = m.positions[m.indices[3 * i + 1]],
         c = m.positions[m.indices[3 * i + 2]];
    Vec2 bary = sampleUniformTriangle(u);
    Vec3 p = a * bary.x + b * bary.y + c * (1 - bary.x - bary.y);
    // Embree's barycentrics of p: b's weight and c's
    const Vec2 uv = uvMap == UvMap::Mesh ? m.uvAt(i, bary.y, 1 - bary.x - bary.y) : analyticParameters(p).uv;
    return {p, normalize(cross(b - a, c - a)), uv};
}

}  // namespace spbpm
