// A participating medium: extinction and scattering coefficients over space, a
// phase function, and the majorants that tracking needs. sigma_s = albedo sigma_t
// everywhere; sigma_t may differ between channels (chromatic extinction), which
// tracking handles with spectral-tracking weights (see tracking.h). A medium may
// emit (volume_emission.h): the source sigma_a Le is then in its coefficients, and
// an EmitterSampler draws the points where it emits.
#pragma once
#include <memory>
#include <string>
#include "core/random.h"
#include "core/rgb.h"
#include "media/emitter_sampler.h"
#include "media/majorant.h"
#include "media/phase_function.h"

namespace spbpm {

class SceneNode;

struct MediumCoefficients {
    Rgb sigmaT, sigmaS;
    Rgb emission;  // sigma_a Le: the radiance emitted per unit length (0 in a medium that does not emit)
};

class Medium {
public:
    Medium(std::string name, PhaseFunction phase, bool greyExtinction)
        : name_(std::move(name)), phase_(phase), greyExtinction_(greyExtinction) {}
    virtual ~Medium() = default;

    /// The coefficients at world point p.
    virtual MediumCoefficients at(Vec3 p) const = 0;
    /// The majorant pieces along o + t d, d unit, t in [0, tMax).
    virtual MajorantIterator majorants(Vec3 o, Vec3 d, float tMax) const = 0;
    /// exp(-integral of sigma_t) over [0, tMax) of o + t d: exact, or an unbiased
    /// estimate (ratio tracking) where no closed form exists.
    virtual Rgb transmittance(Vec3 o, Vec3 d, float tMax, Rng& rng) const = 0;

    const std::string& name() const { return name_; }
    const PhaseFunction& phase() const { return phase_; }
    /// sigma_t is the same in every channel: tracking needs no spectral weights.
    bool greyExtinction() const { return greyExtinction_; }
    /// Whether the medium emits light (at() then fills emission).
    bool emits() const { return emits_; }
    /// Draws the points where it may emit (emits() only; empty until the medium
    /// knows where it lies: a homogeneous one learns its boundary shapes' boxes).
    const EmitterSampler& emitters() const { return emitters_; }
    /// A homogeneous medium that emits: where it may (the boxes of the shapes it fills).
    virtual void setEmitterBoxes(const std::vector<Bounds3>&) {}

protected:
    bool emits_ = false;
    EmitterSampler emitters_;

private:
    std::string name_;
    PhaseFunction phase_;
    bool greyExtinction_;
};

/// Builds a medium from its `media:` entry (homogeneous, vdb); throws SceneError.
std::unique_ptr<Medium> createMedium(const std::string& name, const SceneNode& node);

}  // namespace spbpm
