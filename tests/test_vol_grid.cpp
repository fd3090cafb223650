// Tests of Mitsuba's .vol grids (media/vol_file.h) and the `vol` medium that reads
// them (docs/scene-format.md): the densities Mitsuba 3's gridvolume gives at the
// same points (bench/references/probe_volume.py), its clamp at the grid's faces and
// the zero outside the grid's box (its heterogeneous medium's bounds), and the
// refusal of damaged files and of grids that are no density.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/scene_error.h"
#include "core/scene_node.h"
#include "media/medium.h"
#include "media/vol_file.h"
#include "temp_dir.h"

using namespace spbpm;
using Catch::Matchers::Contains;

namespace {

const std::string kGrids = std::string(SPBPM_SOURCE_DIR) + "/tests/scenes/mitsuba/";

/// The `vol` medium of `keys` (YAML mapping entries), extinction 1 per unit density.
std::unique_ptr<Medium> volMedium(const std::string& keys) {
    return createMedium("grid", SceneNode::parse("m: {type: vol, " + keys + "}\n", kGrids + "probe.yaml").child("m"));
}

/// The transform key of a row-major 4 x 4 matrix given as JSON.
std::string transformKey(const nlohmann::json& rows) {
    std::string text = "transform: [{matrix: [";
    for (const auto& row : rows)
        for (const auto& v : row) text += v.dump() + ", ";
    return text.substr(0, text.size() - 2) + "]}]";
}

/// The error that loading the medium of `keys` throws.
std::string volError(const std::string& keys) {
    try {
        volMedium(keys);
    } catch (const SceneError& e) {
        return e.what();
    }
    FAIL("no error for " << keys);
    return {};
}

/// A .vol file's bytes: the header fields as given, then the values.
std::string volBytes(const char* magic, int version, int encoding, IndexCoord res, int channels, const float box[6],
                     const std::vector<float>& values) {
    std::string bytes(magic, 3);
    bytes += char(version);
    auto put = [&](const auto& v) { bytes.append(reinterpret_cast<const char*>(&v), sizeof v); };
    put(int32_t(encoding));
    for (int r : res) put(int32_t(r));
    put(int32_t(channels));
    for (int i = 0; i < 6; ++i) put(box[i]);
    for (float v : values) put(v);
    return bytes;
}

constexpr float kUnitBox[6] = {0, 0, 0, 1, 1, 1};

}  // namespace

TEST_CASE("vol grids: the densities of Mitsuba 3's gridvolume at the same points", "[vol]") {
    const nlohmann::json probe = nlohmann::json::parse(test::readText(std::string(SPBPM_SOURCE_DIR) +
                                                                      "/tests/references/mitsuba/volume-probe.json"));
    for (const auto& volume : probe.at("probes")) {
        const nlohmann::json& spec = volume.at("volume");
        INFO(spec.dump());
        std::string keys = "file: " + spec.at("filename").get<std::string>();
        if (spec.value("use_grid_bbox", false)) keys += ", use_grid_bbox: true";
        if (spec.contains("to_world")) keys += ", " + transformKey(spec["to_world"]);
        const auto medium = volMedium(keys);
        double worst = 0;
        for (size_t i = 0; i < volume.at("points").size(); ++i) {
            const auto& p = volume["points"][i];
            const double ours = medium->at(Vec3(p[0], p[1], p[2])).sigmaT.r, theirs = volume["values"][i];
            worst = std::max(worst, std::abs(ours - theirs) / std::max(theirs, 1e-3));
        }
        INFO("worst relative difference over " << volume["points"].size() << " points: " << worst);
        CHECK(worst < 1e-5);
    }
}

TEST_CASE("vol grids: edge cells hold their values out to the box's faces, and nothing is beyond", "[vol]") {
    test::TempDir dir;
    const std::string path = dir.file("ramp.vol");
    // 4 x 2 x 2 cells, value 1 + x: cell centres at (x + 1/2) / 4 of the unit cube
    std::vector<float> values;
    for (int i = 0; i < 16; ++i) values.push_back(float(1 + i % 4));
    writeVolFile(path, VolFile{{4, 2, 2}, 1, Vec3(0), Vec3(1), values});
    const auto medium = volMedium("file: " + path + ", scale: 2");
    auto density = [&](float x) { return medium->at(Vec3(x, 0.3f, 0.6f)).sigmaT.r / 2; };
    CHECK(density(0.125f) == Approx(1));
    CHECK(density(0.25f) == Approx(1.5));      // halfway between the first two centres
    CHECK(density(0.01f) == Approx(1));        // held out from the first centre to the face
    CHECK(density(0.999f) == Approx(4));       // and from the last
    CHECK(density(-0.001f) == 0);              // beyond the faces, no medium
    CHECK(density(1.001f) == 0);
    CHECK(medium->at(Vec3(0.5f, -0.001f, 0.5f)).sigmaT.r == 0);
    CHECK(medium->at(Vec3(0.5f, 0.5f, 1.001f)).sigmaT.r == 0);
}

TEST_CASE("vol grids: a file writes and reads back whole", "[vol]") {
    test::TempDir dir;
    const VolFile written{{3, 2, 1}, 3, Vec3(-1, 0, 2), Vec3(1, 0.5f, 3), std::vector<float>(18, 0.25f)};
    writeVolFile(dir.file("a.vol"), written);
    const VolFile read = readVolFile(dir.file("a.vol"));
    CHECK(read.resolution == written.resolution);
    CHECK(read.channels == 3);
    CHECK(read.boxLower.x == -1);
    CHECK(read.boxUpper.z == 3);
    CHECK(read.values == written.values);
}

TEST_CASE("vol grids: damaged files and grids that are no density are refused, naming the file and the key", "[vol]") {
    test::TempDir dir;
    const std::vector<float> eight(8, 1.0f);
    auto refused = [&](const std::string& bytes) {
        const std::string path = dir.file("bad.vol");
        test::writeText(path, bytes);
        const std::string error = volError("file: " + path);
        CHECK_THAT(error, Contains("probe.yaml:1:"));
        CHECK_THAT(error, Contains("file: " + path + ": "));
        return error;
    };
    CHECK_THAT(volError("file: " + dir.file("missing.vol")), Contains("no such file"));
    CHECK_THAT(refused("VOL"), Contains("too short for a .vol file"));
    CHECK_THAT(refused(volBytes("VDB", 3, 1, {2, 2, 2}, 1, kUnitBox, eight)), Contains("does not begin with 'VOL'"));
    CHECK_THAT(refused(volBytes("VOL", 2, 1, {2, 2, 2}, 1, kUnitBox, eight)), Contains("version 2"));
    CHECK_THAT(refused(volBytes("VOL", 3, 3, {2, 2, 2}, 1, kUnitBox, eight)), Contains("encoding is 3"));
    CHECK_THAT(refused(volBytes("VOL", 3, 1, {2, 0, 2}, 1, kUnitBox, {})), Contains("is not positive"));
    CHECK_THAT(refused(volBytes("VOL", 3, 1, {2, 2, 2}, 2, kUnitBox, eight)), Contains("2 channels"));
    CHECK_THAT(refused(volBytes("VOL", 3, 1, {1 << 30, 1 << 30, 1 << 30}, 1, kUnitBox, eight)),
               Contains("more than 2^28"));
    CHECK_THAT(refused(volBytes("VOL", 3, 1, {2, 2, 2}, 1, kUnitBox, std::vector<float>(7, 1.0f))), Contains("truncated"));
    CHECK_THAT(refused(volBytes("VOL", 3, 1, {2, 2, 2}, 1, kUnitBox, std::vector<float>(9, 1.0f))),
               Contains("promises 32 bytes of values, the file holds 36"));
    std::vector<float> withNan = eight;
    withNan[5] = std::numeric_limits<float>::quiet_NaN();
    CHECK_THAT(refused(volBytes("VOL", 3, 1, {2, 2, 2}, 1, kUnitBox, withNan)), Contains("value 5 is not a finite number"));
    const float infiniteBox[6] = {0, 0, 0, 1, std::numeric_limits<float>::infinity(), 1};
    CHECK_THAT(refused(volBytes("VOL", 3, 1, {2, 2, 2}, 1, infiniteBox, eight)), Contains("bounding box is not finite"));
    // Valid files that are no density grid:
    CHECK_THAT(refused(volBytes("VOL", 3, 1, {2, 2, 2}, 3, kUnitBox, std::vector<float>(24, 1.0f))),
               Contains("it has 3 channels; a density grid has 1"));
    std::vector<float> negative = eight;
    negative[1 + 2 * (1 + 2 * 1)] = -0.5f;
    CHECK_THAT(refused(volBytes("VOL", 3, 1, {2, 2, 2}, 1, kUnitBox, negative)),
               Contains("cell (1, 1, 1) holds -0.5"));
    const float flatBox[6] = {0, 0, 0, 1, 0, 1};
    test::writeText(dir.file("flat.vol"), volBytes("VOL", 3, 1, {2, 2, 2}, 1, flatBox, eight));
    const std::string flat = volError("file: " + dir.file("flat.vol") + ", use_grid_bbox: true");
    CHECK_THAT(flat, Contains("use_grid_bbox: "));
    CHECK_THAT(flat, Contains("bounding box is empty"));
    // Found by the fuzzer: a box 1.4e-45 deep over 3 cells, whose cells rounded to
    // 0 and made a singular transform that no one caught.
    const float denormalBox[6] = {-1, -0.5f, 0, 1, 0.5f, 1.4e-45f};
    test::writeText(dir.file("denormal.vol"), volBytes("VOL", 3, 1, {2, 2, 3}, 1, denormalBox, std::vector<float>(12, 1.0f)));
    const std::string denormal = volError("file: " + dir.file("denormal.vol") + ", use_grid_bbox: true");
    CHECK_THAT(denormal, Contains("use_grid_bbox: ") && Contains("too small for its cells"));

}
