// Tests of renderer/output: EXR and PNG writers, atomic files, the accuracy metric.
#include <catch2/catch.hpp>

#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <OpenColorIO/OpenColorIO.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "film/accuracy.h"
#include "output/atomic_file.h"
#include "output/exr.h"
#include "output/provenance.h"
#include "temp_dir.h"
#include "output/png.h"

using namespace spbpm;
namespace fs = std::filesystem;
namespace OCIO = OCIO_NAMESPACE;
using spbpm::test::TempDir;

namespace {

const std::string kOcioConfig = std::string(SPBPM_CONFIG_DIR) + "/ocio/config.ocio";

using spbpm::test::readText;
using spbpm::test::writeText;

FloatImage image2x1(Rgb a, Rgb b) {
    FloatImage im(2, 1);
    im.at(0, 0) = a;
    im.at(1, 0) = b;
    return im;
}

// Message of the std::runtime_error `f` throws (fails the test if it throws none).
template <typename F>
std::string runtimeErrorOf(F&& f) {
    try {
        f();
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    FAIL("no std::runtime_error thrown");
    return {};
}

}  // namespace

TEST_CASE("EXR round trip keeps the beauty and extra channels exactly", "[output][exr]") {
    TempDir dir;
    const std::string path = dir.file("out.exr");
    FloatImage beauty(3, 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) beauty.at(x, y) = {0.1f * x + y, -0.5f * y, 1e6f * x + 1e-7f};
    const NamedChannel error{"error.Y", {0.f, 1.f, 2.f, 3.f, 4.5f, -6.f}};

    writeExr(path, beauty, {error});
    CHECK(dir.entries() == std::vector<std::string>{"out.exr"});

    const FloatImage back = readExr(path);
    REQUIRE(back.width == 3);
    REQUIRE(back.height == 2);
    for (size_t i = 0; i < beauty.pixels.size(); ++i) {
        CHECK(back.pixels[i].r == beauty.pixels[i].r);
        CHECK(back.pixels[i].g == beauty.pixels[i].g);
        CHECK(back.pixels[i].b == beauty.pixels[i].b);
    }

    Imf::InputFile file(path.c_str());
    CHECK(file.header().compression() == Imf::ZIP_COMPRESSION);
    std::vector<std::string> names;
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it) {
        names.push_back(it.name());
        CHECK(it.channel().type == Imf::FLOAT);
    }
    CHECK(names == std::vector<std::string>{"B", "G", "R", "error.Y"});  // EXR sorts by name

    std::vector<float> values(6);
    Imf::FrameBuffer frame;
    frame.insert("error.Y", Imf::Slice::Make(Imf::FLOAT, values.data(), file.header().dataWindow()));
    file.setFrameBuffer(frame);
    file.readPixels(0, 1);
    CHECK(values == error.values);
}

TEST_CASE("EXR header attributes and every channel read back as written", "[output][exr]") {
    TempDir dir;
    const std::string path = dir.file("out.exr");
    FloatImage beauty(2, 1);
    beauty.at(1, 0) = {1, 2, 3};
    ExrMetadata metadata;
    metadata.strings = {{"spbpm:commandLine", "spbpm render 'a b.yaml'"}, {"spbpm:settings", "{\"seed\": 1}"}};
    metadata.numbers = {{"spbpm:iterations", 123456789.0}};  // beyond a float's 2^24
    writeExr(path, beauty, {{"error.Y", {0.25f, 0.5f}}}, metadata);

    const ExrMetadata back = readExrMetadata(path);
    for (const auto& attribute : metadata.strings)
        CHECK(std::find(back.strings.begin(), back.strings.end(), attribute) != back.strings.end());
    CHECK(std::find(back.numbers.begin(), back.numbers.end(), metadata.numbers[0]) != back.numbers.end());

    const ExrChannels channels = readExrChannels(path);
    CHECK((channels.width == 2 && channels.height == 1));
    REQUIRE(channels.channels.size() == 4);
    CHECK(channels.channels[2].name == "R");
    CHECK(channels.channels[2].values == std::vector<float>{0, 1});
    CHECK(channels.channels[3].name == "error.Y");
    CHECK(channels.channels[3].values == std::vector<float>{0.25f, 0.5f});
    CHECK_THROWS_WITH(readExrChannels(dir.file("none.exr")), Catch::Contains("none.exr"));
}

TEST_CASE("SHA-256 of files: the standard's test vectors", "[output]") {
    TempDir dir;
    auto fileWith = [&](const std::string& name, const std::string& bytes) {
        std::ofstream(dir.file(name), std::ios::binary) << bytes;
        return dir.file(name);
    };
    // FIPS 180-2, appendix B.1 and B.2, and the empty message.
    CHECK(sha256OfFile(fileWith("abc", "abc")) == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    CHECK(sha256OfFile(fileWith("two", "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")) ==
          "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    CHECK(sha256OfFile(fileWith("empty", "")) == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    // Bigger than one read of the hasher (1 MiB): a million 'a's, FIPS 180-2 B.3.
    CHECK(sha256OfFile(fileWith("million", std::string(1000000, 'a'))) ==
          "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
    CHECK_THROWS_WITH(sha256OfFile(dir.file("none")), Catch::Contains("none"));
}

TEST_CASE("writeExr rejects malformed extra channels and writes nothing", "[output][exr]") {
    TempDir dir;
    const std::string path = dir.file("bad.exr");
    const FloatImage beauty(2, 2);
    const std::string message = runtimeErrorOf([&] { writeExr(path, beauty, {{"error.Y", {1.f}}}); });
    CHECK_THAT(message, Catch::Contains(path) && Catch::Contains("error.Y"));
    CHECK_THROWS_AS(writeExr(path, beauty, {{"R", {1.f, 2.f, 3.f, 4.f}}}), std::runtime_error);
    CHECK(dir.entries().empty());
}

TEST_CASE("readExr reports missing, garbage, truncated and channel-less files", "[output][exr]") {
    TempDir dir;

    const std::string missing = dir.file("missing.exr");
    CHECK_THAT(runtimeErrorOf([&] { readExr(missing); }), Catch::Contains(missing));

    const std::string garbage = dir.file("garbage.exr");
    writeText(garbage, "this is not an OpenEXR file, just some text that is long enough");
    CHECK_THAT(runtimeErrorOf([&] { readExr(garbage); }), Catch::Contains(garbage));

    // Random-looking pixels compress poorly, so half the file cuts into pixel data.
    const std::string truncated = dir.file("truncated.exr");
    FloatImage big(64, 64);
    for (size_t i = 0; i < big.pixels.size(); ++i) big.pixels[i] = Rgb(float((i * 2654435761u) % 1000));
    writeExr(truncated, big);
    fs::resize_file(truncated, fs::file_size(truncated) / 2);
    CHECK_THAT(runtimeErrorOf([&] { readExr(truncated); }), Catch::Contains(truncated));

    const std::string luminanceOnly = dir.file("y.exr");
    {
        Imf::Header header(1, 1);
        header.channels().insert("Y", Imf::Channel(Imf::FLOAT));
        float y = 1;
        Imf::FrameBuffer frame;
        frame.insert("Y", Imf::Slice::Make(Imf::FLOAT, &y, header.dataWindow()));
        Imf::OutputFile file(luminanceOnly.c_str(), header);
        file.setFrameBuffer(frame);
        file.writePixels(1);
    }
    CHECK_THAT(runtimeErrorOf([&] { readExr(luminanceOnly); }),
               Catch::Contains(luminanceOnly) && Catch::Contains("channel R"));
}

TEST_CASE("the shipped OCIO config validates and encodes sRGB", "[output][png]") {
    OCIO::ConstConfigRcPtr config = OCIO::Config::CreateFromFile(kOcioConfig.c_str());
    CHECK_NOTHROW(config->validate());
    CHECK(std::string(config->getDefaultDisplay()) == "sRGB");
    CHECK(std::string(config->getDefaultView("sRGB")) == "Standard");

    const FloatImage display = linearToDisplay(image2x1(Rgb(0.5f), Rgb(0.0031308f, 0.f, 1.f)), kOcioConfig);
    CHECK(display.at(0, 0).r == Approx(0.735357).margin(1e-5));  // 1.055 * 0.5^(1/2.4) - 0.055
    CHECK(display.at(0, 0).b == Approx(0.735357).margin(1e-5));
    CHECK(display.at(1, 0).r == Approx(0.04045).margin(1e-5));  // 12.92 * 0.0031308
    CHECK(display.at(1, 0).g == Approx(0.0).margin(1e-7));
    CHECK(display.at(1, 0).b == Approx(1.0).margin(1e-5));
}

TEST_CASE("writePng writes clamped, rounded sRGB bytes", "[output][png]") {
    TempDir dir;
    const std::string path = dir.file("out.png");
    const float nan = std::numeric_limits<float>::quiet_NaN();
    FloatImage linear(3, 2);
    linear.at(0, 0) = {0.5f, 0.0031308f, 0.f};  // 187.52 -> 188, 10.31 -> 10
    linear.at(1, 0) = {1.f, 2.f, -1.f};
    linear.at(2, 0) = {nan, 0.2f, 0.f};          // sRGB(0.2) = 0.48453 -> 123.55 -> 124
    linear.at(0, 1) = {0.18f, 0.18f, 0.18f};     // sRGB(0.18) = 0.46136 -> 117.65 -> 118
    linear.at(1, 1) = {1e-4f, 1e30f, 0.9f};      // 12.92e-4 -> 0.33 -> 0; sRGB(0.9) -> 243.45 -> 243
    linear.at(2, 1) = {};
    writePng(path, linear, kOcioConfig);
    CHECK(dir.entries() == std::vector<std::string>{"out.png"});

    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    REQUIRE(png_image_begin_read_from_file(&image, path.c_str()));
    CHECK(image.width == 3);
    CHECK(image.height == 2);
    CHECK(image.format == PNG_FORMAT_RGB);
    std::vector<png_byte> bytes(PNG_IMAGE_SIZE(image));
    REQUIRE(png_image_finish_read(&image, nullptr, bytes.data(), 0, nullptr));
    CHECK(bytes == std::vector<png_byte>{188, 10, 0, 255, 255, 0, 0, 124, 0,
                                         118, 118, 118, 0, 255, 243, 0, 0, 0});
}

TEST_CASE("writePng reports a missing config and writes nothing", "[output][png]") {
    TempDir dir;
    const std::string path = dir.file("out.png");
    const std::string config = dir.file("no-such-config.ocio");
    CHECK_THAT(runtimeErrorOf([&] { writePng(path, FloatImage(1, 1), config); }),
               Catch::Contains(path) && Catch::Contains(config));
    CHECK(dir.entries().empty());
}

TEST_CASE("writeFileAtomically replaces the file or leaves it alone", "[output][atomic]") {
    TempDir dir;
    const std::string path = dir.file("out.txt");
    writeText(path, "old");

    std::string seenTmp;
    writeFileAtomically(path, [&](const std::string& tmp) {
        seenTmp = tmp;
        CHECK(readText(path) == "old");  // not yet replaced while writing
        writeText(tmp, "new");
    });
    CHECK(seenTmp == path + ".tmp." + std::to_string(::getpid()));
    CHECK(readText(path) == "new");
    CHECK(dir.entries() == std::vector<std::string>{"out.txt"});

    CHECK_THROWS_WITH(writeFileAtomically(path,
                                          [](const std::string& tmp) {
                                              writeText(tmp, "half");
                                              throw std::runtime_error("writer failed");
                                          }),
                      "writer failed");
    CHECK(readText(path) == "new");
    CHECK(dir.entries() == std::vector<std::string>{"out.txt"});
}

TEST_CASE("relativeRmsError matches hand-computed values", "[output][accuracy]") {
    // Reference Y = (2, 0): mean 1, eps = 0.01. Estimate Y = (2.5, 0.01):
    // terms 0.25 / (4 + 1e-4) and 1e-4 / (0 + 1e-4) = 1.
    const FloatImage reference = image2x1(Rgb(2.f), Rgb(0.f));
    const FloatImage estimate = image2x1(Rgb(2.5f), Rgb(0.01f));
    CHECK(meanLuminance(reference) == Approx(1.0));
    CHECK(relativeRmsError(estimate, reference) ==
          Approx(std::sqrt((0.25 / 4.0001 + 1.0) / 2)).epsilon(1e-6));
    CHECK(relativeRmsError(reference, reference) == 0);

    // Luminance weights: red Y = 0.2126, blue Y = 0.0722; mean 0.1424, eps = 0.001424.
    const FloatImage colours = image2x1(Rgb(1, 0, 0), Rgb(0, 0, 1));
    const FloatImage swapped = image2x1(Rgb(0, 0, 1), Rgb(1, 0, 0));
    const double d2 = 0.1404 * 0.1404, eps2 = 0.001424 * 0.001424;
    CHECK(meanLuminance(colours) == Approx(0.1424));
    CHECK(relativeRmsError(swapped, colours) ==
          Approx(std::sqrt((d2 / (0.2126 * 0.2126 + eps2) + d2 / (0.0722 * 0.0722 + eps2)) / 2))
              .epsilon(1e-6));
}

TEST_CASE("eps bounds the weight of black pixels", "[output][accuracy]") {
    // A black reference pixel's error is measured against eps: missing it by eps costs 1.
    CHECK(relativeSquaredError(0.5, 0.0, 0.5) == Approx(1.0));
    CHECK(relativeSquaredError(0.0, 0.0, 0.0) == 0);
    CHECK(std::isinf(relativeSquaredError(1e-3, 0.0, 0.0)));

    // Reference Y = (1, 0): eps = 0.005; an estimate of 0.005 on the black pixel costs 1.
    CHECK(relativeRmsError(image2x1(Rgb(1.f), Rgb(0.005f)), image2x1(Rgb(1.f), Rgb(0.f))) ==
          Approx(std::sqrt(0.5)).epsilon(1e-5));

    // An all-black reference leaves eps = 0: exact is 0, anything else infinite.
    const FloatImage black(2, 1);
    CHECK(relativeRmsError(black, black) == 0);
    CHECK(std::isinf(relativeRmsError(image2x1(Rgb(1e-6f), Rgb(0.f)), black)));
}

TEST_CASE("relativeRmsError rejects mismatched or empty images", "[output][accuracy]") {
    CHECK_THROWS_AS(relativeRmsError(FloatImage(2, 1), FloatImage(1, 2)), std::invalid_argument);
    CHECK_THROWS_AS(relativeRmsError(FloatImage(), FloatImage()), std::invalid_argument);
    CHECK_THROWS_AS(meanLuminance(FloatImage()), std::invalid_argument);
}
