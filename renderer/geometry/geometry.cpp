#include "geometry/geometry.h"
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <variant>

namespace spbpm {
namespace {

void throwOnEmbreeError(RTCDevice device, const char* what) {
    RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE) throw std::runtime_error(std::string("Embree: ") + what + " failed (error " + std::to_string(int(e)) + ")");
}

/// Occlusion filter of null surfaces: a shadow ray passes through them.
void passThrough(const RTCFilterFunctionNArguments* args) {
    for (unsigned i = 0; i < args->N; ++i) args->valid[i] = 0;
}

RTCGeometry makeTriangles(RTCDevice device, const TriangleMesh& m) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), m.positions.size()));
    std::memcpy(v, m.positions.data(), m.positions.size() * sizeof(Vec3));
    auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(uint32_t), m.triangleCount()));
    std::memcpy(idx, m.indices.data(), m.indices.size() * sizeof(uint32_t));
    return g;
}

RTCGeometry makeSphere(RTCDevice device, const Sphere& s) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                          4 * sizeof(float), 1));
    v[0] = s.center.x; v[1] = s.center.y; v[2] = s.center.z; v[3] = s.radius;
    return g;
}

Bounds3 triangleBounds(const TriangleMesh& m, size_t t) {
    Bounds3 b;
    for (int k = 0; k < 3; ++k) b.extend(m.positions[m.indices[3 * t + k]]);
    return b;
}

/// Whether a triangle of `surface` lies in the plane of a triangle of `null`
/// (within `window`) where their boxes meet: the two are one place there.
/// Above kMaxPairs pairs it answers yes rather than spend the time.
bool sharesAPlane(const TriangleMesh& null, const TriangleMesh& surface, float window) {
    constexpr double kMaxPairs = 1e8;
    if (double(null.triangleCount()) * double(surface.triangleCount()) > kMaxPairs) return true;
    std::vector<Bounds3> boxes(surface.triangleCount());
    for (size_t t = 0; t < boxes.size(); ++t) boxes[t] = triangleBounds(surface, t);
    for (size_t a = 0; a < null.triangleCount(); ++a) {
        const Vec3 p0 = null.positions[null.indices[3 * a]], p1 = null.positions[null.indices[3 * a + 1]],
                   p2 = null.positions[null.indices[3 * a + 2]];
        const Vec3 n = normalize(cross(p1 - p0, p2 - p0));
        const Bounds3 near = triangleBounds(null, a).grown(window);
        for (size_t b = 0; b < boxes.size(); ++b) {
            if (!near.overlaps(boxes[b])) continue;
            bool inPlane = true;
            for (int k = 0; k < 3; ++k) inPlane &= std::abs(dot(surface.positions[surface.indices[3 * b + k]] - p0, n)) <= window;
            if (inPlane) return true;
        }
    }
    return false;
}

/// Which null surfaces may lie on a scattering surface: a triangle of each in
/// one plane where they meet (mayMeetBoundary first, by their boxes); with a
/// sphere on either side, their boxes meeting is enough.
std::vector<bool> nullSurfacesOnScatterers(const std::vector<Shape>& shapes) {
    std::vector<Bounds3> bounds;
    for (const Shape& s : shapes) bounds.push_back(s.bounds());
    std::vector<bool> touching(shapes.size(), false);
    for (size_t i = 0; i < shapes.size(); ++i) {
        if (!shapes[i].isNullSurface) continue;
        const float window = kCoincidence * shapes[i].offsetScale();
        const auto* null = std::get_if<TriangleMesh>(&shapes[i].geometry);
        for (size_t j = 0; j < shapes.size() && !touching[i]; ++j) {
            if (shapes[j].isNullSurface || !mayMeetBoundary(bounds[i], bounds[j], window)) continue;
            const auto* surface = std::get_if<TriangleMesh>(&shapes[j].geometry);
            touching[i] = !null || !surface || sharesAPlane(*null, *surface, window);
        }
    }
    return touching;
}

}  // namespace

Geometry::Geometry(const std::vector<Shape>& shapes) : shapes_(shapes) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw std::runtime_error("Embree: cannot create a device");
    scene_ = rtcNewScene(device_);
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    auto makeGeometry = [&](const Shape& shape) {
        return std::holds_alternative<Sphere>(shape.geometry) ? makeSphere(device_, std::get<Sphere>(shape.geometry))
                                                              : makeTriangles(device_, std::get<TriangleMesh>(shape.geometry));
    };
    nullOnScatterer_ = nullSurfacesOnScatterers(shapes);
    for (unsigned id = 0; id < shapes.size(); ++id) {
        const Shape& shape = shapes[id];
        if (std::holds_alternative<Sphere>(shape.geometry)) spheres_.push_back(id);
        RTCGeometry g = makeGeometry(shape);
        if (shape.isNullSurface) {
            rtcSetGeometryOccludedFilterFunction(g, &passThrough);
            rtcSetGeometryIntersectFilterFunction(g, &skipWhenScatterersOnly);
        }
        rtcCommitGeometry(g);
        rtcAttachGeometryByID(scene_, g, id);
        rtcReleaseGeometry(g);
        bounds_.extend(shape.bounds());
        if (!shape.isMediumBoundary) continue;
        if (!boundaries_) {
            boundaries_ = rtcNewScene(device_);
            rtcSetSceneFlags(boundaries_, RTC_SCENE_FLAG_ROBUST);
        }
        RTCGeometry b = makeGeometry(shape);
        rtcSetGeometryIntersectFilterFunction(b, &collectCrossing);
        rtcSetGeometryUserData(b, this);
        rtcCommitGeometry(b);
        rtcAttachGeometryByID(boundaries_, b, id);
        rtcReleaseGeometry(b);
    }
    rtcCommitScene(scene_);
    if (boundaries_) rtcCommitScene(boundaries_);
    throwOnEmbreeError(device_, "building the scene");
}

Geometry::~Geometry() {
    if (boundaries_) rtcReleaseScene(boundaries_);
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
}

/// A crossing query's context: Embree hands it to the filter, which records
/// every hit and rejects it, so that traversal goes on to the others.
struct Geometry::CrossingQuery {
    RTCIntersectContext context;  // first, so that Embree's pointer is also ours
    const Ray* ray;
    BoundaryCrossing* out;
    int capacity, count;
};

void Geometry::collectCrossing(const RTCFilterFunctionNArguments* args) {
    auto* query = reinterpret_cast<CrossingQuery*>(args->context);
    const auto* geometry = static_cast<const Geometry*>(args->geometryUserPtr);
    args->valid[0] = 0;
    RTCHit hit{};
    hit.geomID = RTCHitN_geomID(args->hit, args->N, 0);
    hit.primID = RTCHitN_primID(args->hit, args->N, 0);
    hit.u = RTCHitN_u(args->hit, args->N, 0);
    hit.v = RTCHitN_v(args->hit, args->N, 0);
    const Shape& shape = geometry->shapes_[hit.geomID];
    const float t = RTCRayN_tfar(args->ray, args->N, 0);
    SurfaceHit h;
    geometry->hitOn(shape, *query->ray, hit, t, h);
    const BoundaryCrossing crossing{&shape, dot(query->ray->d, h.ng) < 0, t};
    for (int i = 0; i < query->count; ++i)
        if (query->out[i].shape == &shape) {  // a sphere or a closed mesh is met twice: the nearest
            if (t < query->out[i].t) query->out[i] = crossing;
            return;
        }
    if (query->count < query->capacity) query->out[query->count++] = crossing;
}

int Geometry::boundaryCrossings(const Ray& ray, float t0, float t1, BoundaryCrossing* out, int capacity) const {
    if (!boundaries_) return 0;
    CrossingQuery query;
    rtcInitIntersectContext(&query.context);
    query.ray = &ray;
    query.out = out;
    query.capacity = capacity;
    query.count = 0;
    RTCRayHit rh;
    setEmbreeRay(rh.ray, Ray{ray.o, ray.d, t1}, t0);
    rh.hit.geomID = rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(boundaries_, &query.context, &rh);
    return query.count;
}

void Geometry::hitOn(const Shape& shape, const Ray& ray, const RTCHit& rtcHit, float t, SurfaceHit& hit) const {
    if (std::holds_alternative<Sphere>(shape.geometry)) hitOnSphere(shape, ray, t, hit);
    else hitOnTriangles(shape, rtcHit.primID, rtcHit.u, rtcHit.v, hit);
    if (shape.uvMap != UvMap::Mesh) {
        const Shape::Parameters at = shape.analyticParameters(hit.p);
        hit.uv = at.uv;
        hit.dpdu = at.dpdu;
        hit.dpdv = at.dpdv;
    }
}

namespace {

struct NearbyQuery {
    const std::vector<Shape>* shapes;
    std::vector<NearbyPrimitive>* out;
    bool everySurface;
};

/// Embree calls it for each primitive whose bounds meet the query's sphere.
bool collectNearby(RTCPointQueryFunctionArguments* args) {
    auto* query = static_cast<NearbyQuery*>(args->userPtr);
    const Shape& shape = (*query->shapes)[args->geomID];
    if (query->everySurface || !shape.isNullSurface) query->out->push_back({&shape, args->primID});
    return false;  // the query's radius stays
}

}  // namespace

void Geometry::primitivesNear(Vec3 p, float radius, std::vector<NearbyPrimitive>& out, bool everySurface) const {
    out.clear();
    RTCPointQuery query;
    query.x = p.x;
    query.y = p.y;
    query.z = p.z;
    query.radius = radius;
    query.time = 0;
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    NearbyQuery collect{&shapes_, &out, everySurface};
    rtcPointQuery(scene_, &query, &context, &collectNearby, &collect);
    if (!everySurface) return;
    const Bounds3 ball = Bounds3{p, p}.grown(radius);
    for (uint32_t id : spheres_)
        if (ball.overlaps(shapes_[id].bounds())) out.push_back({&shapes_[id], 0});
}

std::optional<SurfaceHit> Geometry::intersect(const Ray& ray) const {
    std::optional<SurfaceHit> result;  // one return object: built in the caller's storage
    if (auto closest = closestHit(ray)) surfaceHit(ray, *closest, result.emplace());
    return result;
}

/// A closest-hit query's context: Embree hands it to the null surfaces' filter,
/// which drops them when the query asks for scattering surfaces only.
struct Geometry::HitQuery {
    RTCIntersectContext context;  // first, so that Embree's pointer is also ours
    bool scatterersOnly;
};

void Geometry::skipWhenScatterersOnly(const RTCFilterFunctionNArguments* args) {
    if (!reinterpret_cast<const HitQuery*>(args->context)->scatterersOnly) return;
    for (unsigned i = 0; i < args->N; ++i) args->valid[i] = 0;
}

std::optional<Geometry::ClosestHit> Geometry::firstHit(const Ray& ray, float tNear, bool scatterersOnly) const {
    HitQuery query;
    rtcInitIntersectContext(&query.context);
    query.scatterersOnly = scatterersOnly;
    RTCRayHit rh;
    setEmbreeRay(rh.ray, ray, tNear);
    rh.hit.geomID = rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &query.context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    return ClosestHit{rh.ray.tfar, &shapes_[rh.hit.geomID], rh.hit.primID, rh.hit.u, rh.hit.v};
}

std::optional<Geometry::ClosestHit> Geometry::closestHit(const Ray& ray) const {
    auto hit = firstHit(ray, 0, false);
    if (!hit || !nullOnScatterer_[hit->shape - shapes_.data()]) return hit;
    // A scattering surface within a few offsets of the null one is the same
    // place, and the hit (see intersect).
    const float window = kCoincidence * hit->shape->offsetScale() / length(ray.d);
    Ray near = ray;
    near.tMax = std::min(ray.tMax, hit->t + window);
    if (auto under = firstHit(near, std::max(0.0f, hit->t - window), true)) return under;
    return hit;
}

void Geometry::surfaceHit(const Ray& ray, const ClosestHit& closest, SurfaceHit& hit) const {
    RTCHit rtcHit;
    rtcHit.primID = closest.primitive;
    rtcHit.u = closest.u;
    rtcHit.v = closest.v;
    hitOn(*closest.shape, ray, rtcHit, closest.t, hit);
    hit.t = closest.t;
    hit.shape = closest.shape;
    hit.primitive = closest.primitive;
}

std::optional<SurfaceHit> Geometry::intersectSurface(const Ray& ray, uint64_t& rays) const {
    SurfaceHit hit;
    if (!intersectSurface(ray, rays, hit)) return std::nullopt;
    return hit;
}

/// Rays are passed by reference and rebuilt field by field: a whole-struct copy
/// of a ray just written field by field stalls on store forwarding, in the
/// innermost loop of every integrator.
bool Geometry::intersectSurface(const Ray& ray, uint64_t& rays, SurfaceHit& out) const {
    auto hit = intersect(ray);
    float travelled = 0;
    for (int crossing = 0; crossing <= kMaxNullCrossings; ++crossing) {
        ++rays;
        if (!hit) return false;
        travelled += hit->t;
        if (!hit->shape->isNullSurface) {
            out = *hit;
            out.t = travelled;
            return true;
        }
        hit = intersect(Ray{offsetOrigin(*hit, ray.d), ray.d, ray.tMax - travelled});
    }
    return false;
}

bool Geometry::occluded(const Ray& ray) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay r;
    setEmbreeRay(r, ray);
    rtcOccluded1(scene_, &context, &r);
    return r.tfar < 0;  // Embree sets tfar to -inf on a hit
}

/// The hit point from the barycentrics (exact to a few ulps of the vertices),
/// the front normal from the winding, the shading normal from the vertex normals,
/// the texture coordinates from the vertices' (or the barycentrics themselves).
void Geometry::hitOnTriangles(const Shape& shape, uint32_t prim, float u, float v, SurfaceHit& hit) const {
    const auto& m = std::get<TriangleMesh>(shape.geometry);
    uint32_t i0 = m.indices[3 * prim], i1 = m.indices[3 * prim + 1], i2 = m.indices[3 * prim + 2];
    Vec3 a = m.positions[i0], b = m.positions[i1], c = m.positions[i2];
    hit.p = a * (1 - u - v) + b * u + c * v;
    hit.ng = normalize(cross(b - a, c - a));
    hit.ns = hit.ng;
    if (!m.normals.empty()) {
        Vec3 n = m.normals[i0] * (1 - u - v) + m.normals[i1] * u + m.normals[i2] * v;
        if (lengthSquared(n) > 0) hit.ns = faceForward(normalize(n), hit.ng);
    }
    // dp/du and dp/dv as Mitsuba 3.9's: from the uv parametrization, or (no uvs,
    // or a degenerate one) of the barycentric one, u = b1, v = b2
    hit.dpdu = b - a;
    hit.dpdv = c - a;
    hit.uv = m.uvAt(prim, u, v);
    if (!m.uvs.empty()) {
        const Vec2 ta = m.uvs[i0], tb = m.uvs[i1], tc = m.uvs[i2];
        const Vec2 duv0{tb.x - ta.x, tb.y - ta.y}, duv1{tc.x - ta.x, tc.y - ta.y};
        const float det = duv0.x * duv1.y - duv0.y * duv1.x;
        if (det != 0) {
            hit.dpdu = ((b - a) * duv1.y - (c - a) * duv0.y) / det;
            hit.dpdv = ((c - a) * duv0.x - (b - a) * duv1.x) / det;
        }
    }
    hit.offsetScale = kRelativeOffset * std::max(magnitude(a), std::max(magnitude(b), magnitude(c)));
}

/// The hit point re-projected onto the sphere, which removes the error of o + t d.
void Geometry::hitOnSphere(const Shape& shape, const Ray& ray, float t, SurfaceHit& hit) const {
    const auto& s = std::get<Sphere>(shape.geometry);
    Vec3 n = normalize(ray.o + ray.d * t - s.center);
    hit.p = s.center + n * s.radius;
    hit.ng = hit.ns = n;
    hit.offsetScale = kRelativeOffset * (magnitude(s.center) + s.radius);
}

}  // namespace spbpm
