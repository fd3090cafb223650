#include "integrators/spbpm/backward_pass.h"
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include "integrators/common/direct_light.h"
#include "integrators/common/media_tracing.h"
#include "integrators/common/integrator.h"
#include "integrators/spbpm/beam_kernel.h"
#include "integrators/spbpm/surface_kernel.h"
#include "core/warp.h"

namespace spbpm {

/// The distance whose pixel footprint is a volume photon's kernel: the path's
/// length, but never less than one mean free path at the collision (nor more
/// than the scene's radius, for a thin medium). Collisions have density
/// sigma_t right from the camera, and a kernel that shrank with the distance
/// to 0 would give an iteration infinite variance: ever smaller kernels caught
/// by ever fewer beams, each with ever more weight (fireflies for a camera in
/// fog). From one mean free path on, the footprint is the plain one.
double BackwardPass::volumeFootprintDistance(Vec3 p, const Medium* medium, double pathLength) const {
    const float sigmaT = medium->at(p).sigmaT.maxValue();
    const double meanFreePath = sigmaT > 0 ? 1.0 / double(sigmaT) : INFINITY;
    return std::max(pathLength, std::min(meanFreePath, double(scene_.sphere.radius)));
}

/// The backward path goes on from its volume photon as the path tracer does, in
/// a direction with density traced.of(p) (weight 1), gathering the indirect light
/// along it (the emission it meets first is direct light, counted at the
/// collision). With the photon's merged.of(p) it covers p exactly, in every direction.
BackwardPass::Traced BackwardPass::traceOn(const VolumePhoton& at, const Medium* medium, const PhaseFunction::Split& traced,
                                           Rng& rng, RayCounts& counts) const {
    const PhaseFunction& phase = medium->phase();
    const Vec2 u = rng.uniform2D();
    auto wi = phase.sampleSplit(at.wo, traced, u, rng.uniform());
    if (!wi) return {};
    ++counts.tracedOn;
    PathStart start{Ray{at.p, *wi}, medium, at.beta, at.segments + 1, true, false};
    const Rgb L = pathRadiance(scene_, trace_, start, rng, counts).total();
    const float p = phase.pdf(at.wo, *wi), below = std::min(p, traced.q) / p;
    return {L * below, L * (1 - below)};
}

/// The squared radius of a photon at `distance` from the camera along its path.
float BackwardPass::radius2(double distance, float radius2Factor) const {
    float footprint = float(distance) * scene_.camera.pixelAngle() * float(spbpm_.initialRadiusPixels);
    return footprint * footprint * radius2Factor;
}

void BackwardPass::leaveSurfacePhoton(const SurfaceHit& hit, const Material& material, Vec3 wo, Rgb beta, int segments,
                                      double pathLength, float radius2Factor, PathEnd& end) const {
    BackwardPhoton& photon = end.surface;
    photon.p = hit.p;
    photon.ng = faceForward(hit.ng, wo);
    photon.ns = faceForward(hit.ns, wo);
    photon.beta = beta;
    if (material.kind() == Material::Kind::Diffuse) {
        photon.f = material.eval(hit, wo, wo);  // Lambertian: any wi of the hemisphere
        photon.glossy = {};
    } else {  // glossy: each deposit evaluates f for its direction
        photon.f = Rgb(1);
        photon.glossy = GlossyPhoton{&material, wo, dot(hit.ng, wo) < 0, hit.uv, hit.dpdu, hit.dpdv};
    }
    photon.radius2 = radius2(pathLength, radius2Factor);
    photon.segments = uint16_t(segments);  // max_depth is at most 65535
    photon.kernel = surfaceKernel(*scene_.geometry, *hit.shape, photon.p, photon.ng, photon.radius2, spbpm_.kernelEdges, end.nearby);
    end.kind = photon.radius2 > 0 ? PathEnd::Kind::Surface : PathEnd::Kind::None;
}

void BackwardPass::leaveVolumePhoton(Vec3 p, const Medium* medium, Vec3 wo, Rgb beta, int segments, double pathLength,
                                     float radius2Factor, MergeShares merge, PathEnd& end, RayCounts& counts) const {
    const float r2 = radius2(volumeFootprintDistance(p, medium, pathLength), radius2Factor);
    const float q = spbpm_.phaseMax();
    end.volume = VolumePhoton{p, wo, beta, medium->phase().g(), {q, merge.below, merge.above}, r2, {}, 0, 0, uint16_t(segments)};
    if (spbpm_.kernelEdges) end.volume.boundary = kernelBoundary(scene_, p, medium, std::sqrt(r2), end.nearby);
    end.kind = r2 > 0 ? PathEnd::Kind::Volume : PathEnd::Kind::None;
}

ComponentRgb BackwardPass::tracePath(uint32_t pixel, Rng& rng, float radius2Factor, ClipShare share, PathEnd& end,
                                     RayCounts& counts) const {
    const Effects effects = trace_.effects;
    const bool direct = effects.has(LightComponent::Direct), volume = effects.has(LightComponent::Volume);
    const CameraSample camera = scene_.cameraSample(pixel, rng);
    Ray ray = camera.ray;
    const Medium* medium = scene_.cameraMedium;
    ComponentRgb L;
    Rgb beta(camera.weight);
    double pathLength = 0;  // for the pixel footprint at the backward photon
    // The last passing vertex's sampled direction: its density and whether a delta
    // lobe drew it (the camera counts as one).
    float chainPdf = 0;
    bool chainSpecular = true;
    end.kind = PathEnd::Kind::None;
    end.traced = {};
    for (int segments = 1; segments <= trace_.maxDepth; ++segments) {
        // Emission on the chain, of the media it crosses and of what it hits, is
        // direct light, weighted against the chain's light sampling.
        EmissionAlongRay emitted{ray.o, chainPdf, chainSpecular, nullptr, {}};
        Scattering event = nextScattering(scene_, ray, medium, rng, beta, counts.backwardRays, direct ? &emitted : nullptr);
        L[LightComponent::Direct] += emitted.L;
        pathLength += double(event.distance);
        Vec3 wo = -ray.d;
        if (event.kind == Scattering::Kind::Medium) {
            // A real collision: direct in-scattered light, and a volume backward
            // photon; all of it volume light.
            if (segments == trace_.maxDepth || !volume) break;
            L[LightComponent::Volume] += beta * directLight(scene_, ScatteringVertex::inMedium(event.p, medium), wo, rng, counts.backwardRays);
            const MergeShares merge = share.pilot ? MergeShares{0, 0} : share.merge;
            leaveVolumePhoton(event.p, medium, wo, beta, segments, pathLength, radius2Factor, merge, end, counts);
            // A photon that merges nothing is left out.
            const float q = spbpm_.phaseMax();
            const bool peaked = medium->phase().maxValue() > q;  // p has a part above the clip
            const bool merges = share.pilot || merge.below > 0 || (merge.above > 0 && peaked);
            if (!merges) end.kind = PathEnd::Kind::None;
            // The rest of p, (1 - below) min(p, q) + (1 - above) (p - q)+, is traced on.
            const PhaseFunction::Split traced{q, 1 - merge.below, 1 - merge.above};
            if (traced.below > 0 || (traced.above > 0 && peaked)) {
                Traced t = traceOn(end.volume, medium, traced, rng, counts);
                if (share.pilot) end.traced = t;
                else L[LightComponent::Volume] += t.below + t.above;
            }
            break;
        }
        const SurfaceHit* hit = event.surface();
        // Everything before the first vertex that keeps a photon is a chain of
        // passing vertices from the camera: specular ones, sampled by their lobes
        // alone, and near-specular ones, which also sample the lights.
        if (direct) L[LightComponent::Direct] += beta * emissionSeen(scene_, ray.o, ray.d, hit, chainPdf, chainSpecular);
        if (!hit || segments == trace_.maxDepth) break;
        ScatteringVertex vertex = ScatteringVertex::onSurface(*hit, medium);
        vertex.choosePart(wo, rng, beta);  // a mixed material's part: the photon holds one with a density
        const Material& material = *vertex.material;
        if (material.keepsPhoton()) {
            if (direct) L[LightComponent::Direct] += beta * directLight(scene_, vertex, wo, rng, counts.backwardRays);
            if (effects.needsForwardRays()) leaveSurfacePhoton(*hit, material, wo, beta, segments, pathLength, radius2Factor, end);
            break;
        }
        if (direct && !material.isSpecular())
            L[LightComponent::Direct] += beta * sampleDirectLight(scene_, vertex, wo, rng, counts.backwardRays);
        auto s = vertex.sample(wo, rng, Transport::Radiance);
        if (!s) break;
        beta *= s->weight;
        chainPdf = s->pdf;
        chainSpecular = s->specular;
        medium = scene_.mediumAcross(*hit, s->wi, medium);
        ray = Ray{offsetOrigin(*hit, s->wi), s->wi};
    }
    return L;
}

/// spbpm-mis: the backward path is the path tracer's, and leaves its photon at
/// its first non-specular vertex, with the merge density A N that the weights of
/// both halves take (path_mis.h).
ComponentRgb BackwardPass::tracePathOn(uint32_t pixel, Rng& rng, float radius2Factor, MergePlan plan, PathEnd& end,
                                       RayCounts& counts) const {
    struct Photon final : PhotonAtFirstVertex {
        const BackwardPass& pass;
        float radius2Factor;
        double forwardRays;
        PathEnd& end;
        RayCounts& counts;
        // The techniques that go on past the photon have its density times the
        // continuation: its merges' A N is divided by it (path_mis.h).
        const double continuation;
        Photon(const BackwardPass& p, float f, MergePlan plan, PathEnd& e, RayCounts& c)
            : pass(p), radius2Factor(f), forwardRays(plan.forwardRays), end(e), counts(c), continuation(plan.continuation) {}
        Left leave(const ScatteringVertex& v, Vec3 wo, Rgb beta, int segments, double pathLength) override {
            const Effects effects = pass.trace_.effects;
            if (forwardRays == 0) return {};  // no merge planned: no photon, the path tracer's weights
            if (v.hit && effects.needsForwardRays()) {
                pass.leaveSurfacePhoton(*v.hit, *v.material, wo, beta, segments, pathLength, radius2Factor, end);
                end.surface.mergeDensity = float(double(end.surface.kernel.area) * forwardRays / continuation);
            } else if (!v.hit && effects.has(LightComponent::Volume)) {
                // Both parts of p merged: the weights share it between merge and path.
                pass.leaveVolumePhoton(v.p, v.medium, wo, beta, segments, pathLength, radius2Factor, {1, 1}, end, counts);
                end.volume.mergeDensity = float(kPi * double(end.volume.radius2) * forwardRays / continuation);
            }
            if (end.kind == PathEnd::Kind::None) return {};
            const double mergeDensity = end.kind == PathEnd::Kind::Surface ? end.surface.mergeDensity : end.volume.mergeDensity;
            // A photon whose merges would weigh 0 (a kernel of no area) is left out:
            // its maps read a density of 0 as SPBPM's weight 1.
            if (!(mergeDensity > 0)) {
                end.kind = PathEnd::Kind::None;
                return {};
            }
            return {mergeDensity, float(continuation)};
        }
        void wentOn(Rgb light) override {
            if (light.isFinite()) counts.pathLight += double(luminance(light));
        }
    } photon(*this, radius2Factor, plan, end, counts);
    const CameraSample camera = scene_.cameraSample(pixel, rng);
    end.kind = PathEnd::Kind::None;
    return pathRadiance(scene_, trace_, PathStart{camera.ray, scene_.cameraMedium, Rgb(camera.weight)}, rng, counts, &photon);
}

BackwardPass::Result BackwardPass::trace(std::span<const uint32_t> pixels, int64_t index, double radius2Factor,
                                         ClipShare share, MergePlan plan, RayCounts& counts) const {
    Result result;
    const size_t n = pixels.size();
    result.direct.resize(n);
    if (share.pilot) result.traced.resize(n);
    // Each thread keeps the photons it found; no per-pixel array is filled serially.
    struct Found {
        std::vector<BackwardPhoton> surface;
        std::vector<VolumePhoton> volume;
        RayCounts counts;
    };
    tbb::enumerable_thread_specific<Found> local;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
        Found& f = local.local();
        RayCounts& c = f.counts;
        PathEnd end;
        for (size_t i = r.begin(); i != r.end(); ++i) {
            Rng rng = cameraPathRng(trace_, index, pixels[i]);
            ComponentRgb L = spbpm_.continuePaths
                                 ? tracePathOn(pixels[i], rng, float(radius2Factor), plan, end, c)
                                 : tracePath(pixels[i], rng, float(radius2Factor), share, end, c);
            if (share.pilot) result.traced[i] = end.traced;
            if (!L.total().isFinite()) {
                ++c.rejectedSamples;
                L = {};
            }
            result.direct[i] = L;
            ++c.backwardPaths;
            if (end.kind == PathEnd::Kind::Surface) {
                end.surface.slot = uint32_t(i);
                if (end.surface.beta.isFinite()) f.surface.push_back(end.surface);
                else ++c.rejectedSamples;
            } else if (end.kind == PathEnd::Kind::Volume) {
                end.volume.slot = uint32_t(i);
                if (end.volume.beta.isFinite()) f.volume.push_back(end.volume);
                else ++c.rejectedSamples;
            }
        }
    });
    size_t surfaceCount = 0, volumeCount = 0;
    for (const Found& f : local) {
        surfaceCount += f.surface.size();
        volumeCount += f.volume.size();
    }
    result.photons.reserve(surfaceCount);
    result.volumePhotons.reserve(volumeCount);
    for (const Found& f : local) {
        counts += f.counts;
        result.photons.insert(result.photons.end(), f.surface.begin(), f.surface.end());
        result.volumePhotons.insert(result.volumePhotons.end(), f.volume.begin(), f.volume.end());
    }
    return result;
}

}  // namespace spbpm
