// Helpers for tests that check an integrator's mean against an exact value or
// against another integrator: iterations are independent estimates, so the
// spread of their per-iteration means gives each region mean its standard error.
#pragma once
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <functional>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>
#include "integrators/block_estimates.h"
#include "integrators/registry.h"
#include "scene/scene.h"

namespace spbpm::test {

/// One of the project's scene files (path relative to the source tree) with its
/// text edited by each (pattern, replacement) pair and its film resized to size^2.
inline std::unique_ptr<Scene> loadProjectScene(const std::string& relative, int size,
                                               const std::vector<std::pair<std::string, std::string>>& edits = {}) {
    std::string path = std::string(SPBPM_SOURCE_DIR) + "/" + relative;
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    for (const auto& [pattern, replacement] : edits) yaml = std::regex_replace(yaml, std::regex(pattern), replacement);
    yaml = std::regex_replace(yaml, std::regex("width: 256"), "width: " + std::to_string(size));
    yaml = std::regex_replace(yaml, std::regex("height: 256"), "height: " + std::to_string(size));
    return Scene::fromText(yaml, path);
}

/// Edits that give loadProjectScene the Cornell box with glossy surfaces: a rough gold large box, a rough glass
/// small box and a rough plastic floor (all keep backward photons, the glass
/// from either side), a near-specular copper back wall (passed on: the
/// backward path samples its BSDF and the lights under MIS).
inline const std::vector<std::pair<std::string, std::string>> kGlossyCornellBox = {
    {"materials:\n", "materials:\n  gold: {type: roughconductor, distribution: ggx, alpha: 0.3, material: Au}\n"
                     "  frosted: {type: roughdielectric, alpha: 0.4, ior: 1.5}\n"
                     "  polished: {type: roughconductor, alpha: 0.15, material: Cu, reflectance: 0.8}\n"
                     "  plastic: {type: roughplastic, distribution: ggx, alpha: 0.15, diffuse_reflectance: [0.8, 0.7, 0.6]}\n"},
    {"name: floor,      type: rectangle, material: white", "name: floor, type: rectangle, material: plastic"},
    {"large-box, type: cube, material: white", "large-box, type: cube, material: gold"},
    // the glass box stands clear of the floor: a glass face that touches another
    // surface is a different scene to every renderer (rays leave it below the floor)
    {"small-box, type: cube, material: white, transform: \\[\\{translate: \\[0.335, -0.7,",
     "small-box, type: cube, material: frosted, transform: [{translate: [0.335, -0.69,"},
    {"name: back,       type: rectangle, material: white", "name: back, type: rectangle, material: polished"},
};

/// Edits that give loadProjectScene the Cornell box of two-part materials: a
/// smooth plastic floor, a red nonlinear plastic small box (their mirrors pass
/// backward paths on, their bases keep the photons), a large box that is a
/// checkered mask over white (seen into through its holes) and a back wall
/// that is a mask over plastic (three parts).
inline const std::vector<std::pair<std::string, std::string>> kLayeredCornellBox = {
    {"materials:\n", "materials:\n  plastic: {type: plastic, diffuse_reflectance: [0.8, 0.7, 0.6]}\n"
                     "  red-plastic: {type: plastic, ior: 1.6, nonlinear: true, specular_reflectance: 0.8,"
                     " diffuse_reflectance: [0.7, 0.1, 0.1]}\n"
                     "  lattice: {type: mask, opacity: {type: checkerboard, color0: 0.9, color1: 0.15}, bsdf: {type: diffuse,"
                     " reflectance: 0.8}}\n"
                     "  veiled: {type: mask, opacity: 0.7, bsdf: {type: plastic, diffuse_reflectance: [0.3, 0.4, 0.7]}}\n"},
    {"name: floor,      type: rectangle, material: white", "name: floor, type: rectangle, material: plastic"},
    {"small-box, type: cube, material: white", "small-box, type: cube, material: red-plastic"},
    {"large-box, type: cube, material: white", "large-box, type: cube, material: lattice"},
    {"name: back,       type: rectangle, material: white", "name: back, type: rectangle, material: veiled"},
};

/// Edits that give loadProjectScene the Cornell box of normal and bump maps: an
/// egg-crate of bumps (tests/scenes/textures/normals.png) on a diffuse floor
/// (Lambertian in a bent frame: glossy photons), a rough gold large box, a
/// smooth mirror small box (it passes paths on), a back wall bent the same
/// way everywhere, mirrored from the back, and a red wall bumped by a height map.
inline const std::vector<std::pair<std::string, std::string>> kBumpyCornellBox = {
    {"materials:\n", "materials:\n"
                     "  bumpy-floor: {type: normalmap, normalmap: {type: bitmap, filename: ../../tests/scenes/textures/normals.png,"
                     " raw: true, to_uv: [{scale: 3}]}, bsdf: {type: diffuse, reflectance: 0.75}}\n"
                     "  hammered-gold: {type: normalmap, normalmap: {type: bitmap, filename: ../../tests/scenes/textures/normals.png,"
                     " raw: true}, bsdf: {type: roughconductor, alpha: 0.35, material: Au}}\n"
                     "  hammered-mirror: {type: normalmap, normalmap: {type: bitmap, filename: ../../tests/scenes/textures/normals.png,"
                     " raw: true}, shadow_terminator: false, bsdf: {type: conductor}}\n"
                     "  tilted-wall: {type: normalmap, normalmap: [0.65, 0.45, 0.95], mirrored_back: true, bsdf: {type: diffuse, reflectance: 0.7}}\n"
                     "  bumped-red: {type: bumpmap, height: {type: bitmap, filename: ../../tests/scenes/textures/grey.png, raw: true},"
                     " scale: 0.1, bsdf: {type: diffuse, reflectance: [0.570068, 0.0430135, 0.0443706]}}\n"},
    {"name: floor,      type: rectangle, material: white", "name: floor, type: rectangle, material: bumpy-floor"},
    {"large-box, type: cube, material: white", "large-box, type: cube, material: hammered-gold"},
    {"small-box, type: cube, material: white", "small-box, type: cube, material: hammered-mirror"},
    {"name: back,       type: rectangle, material: white", "name: back, type: rectangle, material: tilted-wall"},
    {"name: red-wall,   type: rectangle, material: red", "name: red-wall, type: rectangle, material: bumped-red"},
};

/// The Cornell box of Mitsuba's principled BSDF: a clearcoated floor, a brushed
/// metal box, a frosted box that transmits (near-specular: backward paths pass it),
/// a red wall of sheen and flat subsurface, and a back wall half transmitting.
inline const std::vector<std::pair<std::string, std::string>> kPrincipledCornellBox = {
    {"materials:\n", "materials:\n"
                     "  coated-floor: {type: principled, base_color: 0.75, roughness: 0.6, clearcoat: 0.8, clearcoat_gloss: 0.5}\n"
                     "  brushed: {type: principled, base_color: [0.9, 0.6, 0.3], metallic: 1, roughness: 0.7, anisotropic: 0.6}\n"
                     "  frosted: {type: principled, base_color: [0.9, 0.95, 0.9], spec_trans: 1, roughness: 0.4, one_sided: true}\n"
                     "  velvet: {type: principled, base_color: [0.570068, 0.0430135, 0.0443706], sheen: 1, sheen_tint: 0.5,"
                     " flatness: 0.6, roughness: 0.8}\n"
                     "  veiled: {type: principled, base_color: 0.7, spec_trans: 0.5, roughness: 0.6, one_sided: true}\n"},
    {"name: floor,      type: rectangle, material: white", "name: floor, type: rectangle, material: coated-floor"},
    {"large-box, type: cube, material: white", "large-box, type: cube, material: brushed"},
    // standing clear of the floor, as the glossy box's glass (kGlossyCornellBox)
    {"small-box, type: cube, material: white, transform: \\[\\{translate: \\[0.335, -0.7,",
     "small-box, type: cube, material: frosted, transform: [{translate: [0.335, -0.69,"},
    {"name: back,       type: rectangle, material: white", "name: back, type: rectangle, material: veiled"},
    {"name: red-wall,   type: rectangle, material: red", "name: red-wall, type: rectangle, material: velvet"},
};

using spbpm::BlockEstimates;
using spbpm::Estimate;
using spbpm::renderBlocks;
using spbpm::sigmas;

/// What a comparison can see: the largest standard error of the difference of
/// two estimates it accepts, relative to the image's mean over the image, and in
/// each block relative to the block's mean or the image's, whichever is larger
/// (a dark block is judged against the image). A bias of 4 times that fails; a
/// test with less power fails too.
struct Power {
    double image = 0.0075, block = 0.02;
};

/// The standard error of the difference of two independent estimates.
inline double differenceError(const Estimate& a, const Estimate& b) {
    return std::hypot(a.standardError, b.standardError);
}

/// Checks that two renders' means agree within 4 standard errors over the image
/// and in every block, and that those standard errors are within `power`.
inline void checkEstimatesAgree(const BlockEstimates& a, const BlockEstimates& b, const std::string& nameA,
                                const std::string& nameB, Power power = {}) {
    INFO(nameA << " " << a.whole.mean << " +- " << a.whole.standardError << ", " << nameB << " " << b.whole.mean
               << " +- " << b.whole.standardError);
    const double scale = 0.5 * std::abs(a.whole.mean + b.whole.mean);
    CHECK(sigmas(a.whole, b.whole) < 4);
    CHECK(differenceError(a.whole, b.whole) <= power.image * scale);
    for (size_t i = 0; i < a.blocks.size(); ++i) {
        INFO("block " << i << ": " << nameA << " " << a.blocks[i].mean << " +- " << a.blocks[i].standardError << ", "
                      << nameB << " " << b.blocks[i].mean << " +- " << b.blocks[i].standardError);
        CHECK(sigmas(a.blocks[i], b.blocks[i]) < 4);
        const double blockScale = std::max(scale, 0.5 * std::abs(a.blocks[i].mean + b.blocks[i].mean));
        CHECK(differenceError(a.blocks[i], b.blocks[i]) <= power.block * blockScale);
    }
}

struct Agreement {
    BlockEstimates pt, spbpm;
};

/// Renders the scene with the path tracer and with SPBPM (its radius scaled by
/// radiusScale, e.g. to keep a small test film's world radius that of a full
/// render) and checks that their means agree within 4 standard errors over the
/// image and in every block, with `power`.
inline RenderSettings integratorSettings(const Scene& scene, IntegratorType integrator, double radiusScale = 1,
                                         TechniqueBudgetKind budget = TechniqueBudgetKind::Fixed) {
    RenderSettings settings = RenderSettings::ofScene(scene);
    settings.integrator = integrator;
    // spbpm-mis's budget chooses for equal time; the counts of iterations of the
    // tests give the power for the default fixed mix (4 forward rays, every path going on).
    settings.spbpm.techniqueBudget = budget;
    settings.spbpm.initialRadiusPixels *= radiusScale;
    return settings;
}

inline Agreement checkIntegratorsAgree(const Scene& scene, int ptIterations, int photonIterations, int blockSize,
                                       double radiusScale = 1, Power power = {},
                                       IntegratorType photonIntegrator = IntegratorType::Spbpm,
                                       TechniqueBudgetKind budget = TechniqueBudgetKind::Fixed) {
    Agreement r{renderBlocks(scene, integratorSettings(scene, IntegratorType::PathTracer), ptIterations, blockSize),
                renderBlocks(scene, integratorSettings(scene, photonIntegrator, radiusScale, budget), photonIterations, blockSize)};
    checkEstimatesAgree(r.pt, r.spbpm, "pt", std::string(kIntegratorNames.name(photonIntegrator)), power);
    return r;
}

/// The same for several photon integrators against one path-traced reference.
inline void checkIntegratorsAgree(const Scene& scene, int ptIterations, int photonIterations, int blockSize,
                                  double radiusScale, std::initializer_list<IntegratorType> photonIntegrators) {
    const BlockEstimates pt = renderBlocks(scene, integratorSettings(scene, IntegratorType::PathTracer), ptIterations, blockSize);
    for (IntegratorType integrator : photonIntegrators) {
        const std::string name(kIntegratorNames.name(integrator));
        INFO(name);
        checkEstimatesAgree(pt, renderBlocks(scene, integratorSettings(scene, integrator, radiusScale), photonIterations, blockSize),
                            "pt", name);
    }
}

}  // namespace spbpm::test
