#include "media/grid_medium.h"
#include <cmath>
#include <stdexcept>
#include "media/tracking.h"
#include "media/vol_file.h"
#include "core/scene_node.h"

namespace spbpm {

GridMedium::GridMedium(std::string name, std::unique_ptr<DensityGrid> grid, const Transform& indexToWorld, Rgb sigmaT,
                       Rgb albedo, PhaseFunction phase)
    : Medium(std::move(name), phase, sigmaT.r == sigmaT.g && sigmaT.g == sigmaT.b), grid_(std::move(grid)),
      worldToIndex_(indexToWorld.inverse()), sigmaT_(sigmaT), sigmaS_(sigmaT * albedo),
      majorants_(grid_->voxels(), worldToIndex_, grid_->readLower(), grid_->readUpper(), sigmaT.maxValue(),
                 float(std::cbrt(std::abs(indexToWorld.determinant3())))) {}

void GridMedium::setAlbedoGrid(std::unique_ptr<DensityGrid> albedoGrid, const Transform& albedoToWorld) {
    albedoGrid_ = std::move(albedoGrid);
    worldToAlbedoIndex_ = albedoToWorld.inverse();
}

void GridMedium::setEmission(std::unique_ptr<VolumeEmission> emission) {
    emission_ = std::move(emission);
    emitters_ = emission_->sampler();
    emits_ = true;
}

GridMedium::~GridMedium() = default;

namespace {

/// What the `vdb` and `vol` media share: the extinction and albedo per unit
/// density, the phase function, and the placement after the grid's own.
struct GridCoefficients {
    Rgb sigmaT, albedo;
    Transform transform;
    PhaseFunction phase;
};

GridCoefficients readGridCoefficients(const SceneNode& node) {
    GridCoefficients c;
    c.sigmaT = node.getRgbIn("sigma_t", Rgb(1), 0, INFINITY) * float(node.getNumberIn("scale", 1, 0, INFINITY));
    c.albedo = node.getRgbIn("albedo", Rgb(1), 0, 1);
    c.transform = node.getTransform("transform");
    if (c.transform.determinant3() == 0) node.failAt("transform", "is singular");
    c.phase = PhaseFunction::ofMedium(node);
    return c;
}

/// Index (x, y, z) of a .vol file's grid, the centre of cell (x, y, z), in the unit
/// cube where Mitsuba's gridvolume lays its cells, ((x, y, z) + 1/2) / res, or in
/// the file's own box when useFileBox (Mitsuba's use_grid_bbox).
Transform volIndexToLocal(const VolFile& vol, bool useFileBox) {
    Vec3 lower(0, 0, 0), extent(1, 1, 1);
    if (useFileBox) lower = vol.boxLower, extent = vol.boxUpper - vol.boxLower;
    const Vec3 cell(extent.x / float(vol.resolution[0]), extent.y / float(vol.resolution[1]), extent.z / float(vol.resolution[2]));
    return Transform::translate(lower) * Transform::scale(cell) * Transform::translate(Vec3(0.5f, 0.5f, 0.5f));
}

/// The .vol file's one channel as densities; a file of more channels or a
/// negative value is an error at `file`, naming the cell.
std::unique_ptr<DensityGrid> volDensity(const VolFile& vol, const std::string& path, const SceneNode& node,
                                        const Transform& indexToWorld) {
    if (vol.channels != 1)
        node.failAt("file", path + ": it has " + std::to_string(vol.channels) +
                                " channels; a density grid has 1 (spbpm does not render colour extinction grids)");
    const size_t nx = size_t(vol.resolution[0]), ny = size_t(vol.resolution[1]);
    for (size_t i = 0; i < vol.values.size(); ++i)
        if (vol.values[i] < 0)
            node.failAt("file", path + ": cell (" + std::to_string(i % nx) + ", " + std::to_string(i / nx % ny) + ", " +
                                    std::to_string(i / nx / ny) + ") holds " + std::to_string(vol.values[i]) +
                                    "; densities must be non-negative");
    return DensityGrid::ofCells(vol.resolution, vol.values, indexToWorld);
}

}  // namespace

// Keys of the `vdb` medium:
// | key         | default   | range         | meaning                                                       |
// |-------------|-----------|---------------|---------------------------------------------------------------|
// | file        | required  |               | the OpenVDB file                                              |
// | grid        | density   |               | the name of the float grid in it                              |
// | albedo_grid | none      |               | a float grid of the file, values in [0, 1], that multiplies albedo |
// | scale       | 1         | [0, inf)      | multiplies the density                                        |
// | sigma_t     | 1         | [0, inf)      | extinction at density 1, a colour                             |
// | albedo      | 1         | [0, 1]        | a colour: sigma_s = albedo * sigma_t (times albedo_grid's value) |
// | phase       | isotropic | isotropic, hg | the phase function, a mapping with a type                     |
// | transform   | identity  |               | applied after the grid's own transform (and the other grids') |
// | emission_grid | none    |               | a float or vec3 grid of the file: Le = emission_scale * value * emission; emits sigma_a Le |
// | emission    | 1         | [0, inf)      | the colour of emission_grid's light                           |
// | temperature_grid | none |               | a float grid of the file: Le = emission_scale * B(temperature_scale * value + temperature_offset) |
// | temperature_scale | 1   | [0, inf)      | kelvin per unit of temperature_grid                           |
// | temperature_offset | 0  |               | kelvin added after the scale                                  |
// | emission_scale | 1      | [0, inf)      | multiplies Le                                                 |
std::unique_ptr<Medium> GridMedium::create(const std::string& name, const SceneNode& node) {
    std::string file = node.resolvePath(node.getString("file"));
    std::string gridName = node.getString("grid", "density");
    // The file's other grids, each named at its own key.
    struct Named {
        const char* key;
        std::string grid;
        DensityGrid::Request request;
    };
    std::vector<Named> others = {{"albedo_grid", node.getString("albedo_grid", ""), {"", 1, "albedos"}},
                                 {"emission_grid", node.getString("emission_grid", ""), {"", INFINITY, "emission values", true}},
                                 {"temperature_grid", node.getString("temperature_grid", ""), {"", INFINITY, "temperatures"}}};
    const Named &albedo = others[0], &emission = others[1], &temperature = others[2];
    if (!emission.grid.empty() && !temperature.grid.empty())
        node.failAt("temperature_grid", "give either emission_grid or temperature_grid");
    const GridCoefficients c = readGridCoefficients(node);
    // Each emission key needs the grid it applies to.
    for (const auto& [key, grid] : {std::pair{"emission", &emission}, {"temperature_scale", &temperature}, {"temperature_offset", &temperature}})
        if (node.has(key) && grid->grid.empty()) node.failAt(key, std::string("applies to ") + grid->key + ", which is not given");
    if (node.has("emission_scale") && emission.grid.empty() && temperature.grid.empty())
        node.failAt("emission_scale", "applies to emission_grid or temperature_grid, and neither is given");
    const Rgb colour = node.getRgbIn("emission", Rgb(1), 0, INFINITY);
    const float kelvinScale = float(node.getNumberIn("temperature_scale", 1, 0, INFINITY));
    const float kelvinOffset = float(node.getNumberIn("temperature_offset", 0, -INFINITY, INFINITY));
    const float emissionScale = float(node.getNumberIn("emission_scale", 1, 0, INFINITY));
    node.finish();
    std::vector<DensityGrid::Request> requests = {{gridName}};
    for (Named& o : others)
        if (!o.grid.empty()) requests.push_back({o.grid, o.request.largest, o.request.values, o.request.colour});
    std::vector<std::unique_ptr<DensityGrid>> grids;
    try {
        grids = DensityGrid::loadAll(file, requests);
    } catch (const std::runtime_error& e) {
        // (A fault of another grid's own, such as a missing grid or an albedo above 1, is told at its key.)
        const char* key = "file";
        for (const Named& o : others)
            if (!o.grid.empty() && std::string(e.what()).find("grid '" + o.grid + "': ") != std::string::npos) key = o.key;
        node.failAt(key, e.what());
    }
    const Transform indexToWorld = c.transform * grids[0]->indexToWorld();
    auto medium = std::make_unique<GridMedium>(name, std::move(grids[0]), indexToWorld, c.sigmaT, c.albedo, c.phase);
    size_t next = 1;
    if (!albedo.grid.empty()) {
        const Transform albedoToWorld = c.transform * grids[next]->indexToWorld();
        medium->setAlbedoGrid(std::move(grids[next++]), albedoToWorld);
    }
    if (!emission.grid.empty() || !temperature.grid.empty()) {
        if (c.albedo.r == 1 && c.albedo.g == 1 && c.albedo.b == 1 && albedo.grid.empty())
            node.failAt(emission.grid.empty() ? "temperature_grid" : "emission_grid",
                        "a medium emits sigma_a Le, and this one absorbs nothing (give it an albedo below 1)");
        const Transform toWorld = c.transform * grids[next]->indexToWorld();
        // A float grid is one, a vec3 one its channels r, g, b and their luminance (DensityGrid::loadAll).
        std::vector<std::unique_ptr<DensityGrid>> channels;
        for (size_t i = next; i < grids.size(); ++i) channels.push_back(std::move(grids[i]));
        auto Le = emission.grid.empty()
                      ? VolumeEmission::ofTemperatureGrid(std::move(channels.front()), toWorld, kelvinScale, kelvinOffset, emissionScale)
                      : VolumeEmission::ofEmissionGrid(std::move(channels), toWorld, colour, emissionScale);
        if (!Le->finite()) node.failAt("emission_scale", "the emitted radiance overflows");
        medium->setEmission(std::move(Le));
    }
    return medium;
}

// Keys of the `vol` medium:
// | key           | default   | range         | meaning                                                       |
// |---------------|-----------|---------------|---------------------------------------------------------------|
// | file          | required  |               | the Mitsuba .vol file, of one channel: the density            |
// | use_grid_bbox | false     |               | the cells fill the file's bounding box, not the unit cube     |
// | scale         | 1         | [0, inf)      | multiplies the density                                        |
// | sigma_t       | 1         | [0, inf)      | extinction at density 1, a colour                             |
// | albedo        | 1         | [0, 1]        | a colour: sigma_s = albedo * sigma_t                          |
// | phase         | isotropic | isotropic, hg | the phase function, a mapping with a type                     |
// | transform     | identity  |               | places the unit cube (or the file's box) in the world         |
std::unique_ptr<Medium> GridMedium::createVol(const std::string& name, const SceneNode& node) {
    std::string file = node.resolvePath(node.getString("file"));
    const bool useFileBox = node.getBool("use_grid_bbox", false);
    const GridCoefficients c = readGridCoefficients(node);
    node.finish();
    VolFile vol;
    try {
        vol = readVolFile(file);
    } catch (const std::runtime_error& e) {
        node.failAt("file", e.what());
    }
    const Vec3 extent = vol.boxUpper - vol.boxLower;
    // (A cell, the box over the cells, must not round to 0: a denormal box did, found by the fuzzer.)
    const IndexCoord& r = vol.resolution;
    if (useFileBox && !(extent.x / float(r[0]) > 0 && extent.y / float(r[1]) > 0 && extent.z / float(r[2]) > 0))
        node.failAt("use_grid_bbox", file + ": the file's bounding box is empty on an axis, or too small for its cells");
    std::unique_ptr<DensityGrid> grid = volDensity(vol, file, node, c.transform * volIndexToLocal(vol, useFileBox));
    const Transform indexToWorld = grid->indexToWorld();
    return std::make_unique<GridMedium>(name, std::move(grid), indexToWorld, c.sigmaT, c.albedo, c.phase);
}

MediumCoefficients GridMedium::at(Vec3 p) const {
    const float density = grid_->density(worldToIndex_.point(p));
    const float a = albedoGrid_ ? albedoGrid_->density(worldToAlbedoIndex_.point(p)) : 1.0f;
    MediumCoefficients c{sigmaT_ * density, sigmaS_ * (density * a), {}};
    if (emission_ && density > 0) c.emission = (c.sigmaT - c.sigmaS) * emission_->Le(p);
    return c;
}

Rgb GridMedium::transmittance(Vec3 o, Vec3 d, float tMax, Rng& rng) const {
    return ratioTrackingTransmittance(*this, o, d, tMax, rng);
}

}  // namespace spbpm
