#include "jobs/report_pictures.h"
#include <openssl/evp.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include "core/rgb.h"
#include "output/exr.h"
#include "output/png.h"
#include "output/render_outputs.h"
#include "output/atomic_file.h"
#include <filesystem>
#include <nlohmann/json.hpp>

namespace spbpm {

namespace {

/// The error map's colours (display values) at z = -4, -2, 0, 2, 4: a
/// diverging blue-white-red scale, so that the sign of an error reads at a glance.
constexpr Rgb kErrorColours[] = {{0.02f, 0.19f, 0.38f}, {0.26f, 0.58f, 0.76f}, {0.97f, 0.97f, 0.97f},
                                 {0.84f, 0.38f, 0.30f}, {0.40f, 0.00f, 0.12f}};
constexpr int kErrorStops = int(std::size(kErrorColours));
constexpr Rgb kUndefinedColour{0.5f, 0.5f, 0.5f};  // no error known (not finite)

Rgb errorColour(double z) {
    if (!std::isfinite(z)) return std::isnan(z) ? kUndefinedColour : kErrorColours[z < 0 ? 0 : kErrorStops - 1];
    const double t = std::clamp((z / kErrorMapRange + 1) / 2, 0.0, 1.0) * (kErrorStops - 1);
    const int i = std::min(int(t), kErrorStops - 2);
    const float f = float(t - i);
    const Rgb &a = kErrorColours[i], &b = kErrorColours[i + 1];
    return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

/// Box-filters blocks of pixels down to at most kPictureWidth wide (partial
/// blocks at the right and the bottom are left out; a film less tall than a
/// block keeps one row of them).
FloatImage scaledDown(const FloatImage& image) {
    const int f = std::max(1, (image.width + kPictureWidth - 1) / kPictureWidth);
    if (f == 1) return image;
    FloatImage out(image.width / f, std::max(1, image.height / f));
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            double sum[3] = {0, 0, 0};
            int n = 0;
            for (int dy = 0; dy < f && y * f + dy < image.height; ++dy)
                for (int dx = 0; dx < f; ++dx, ++n)
                    for (int c = 0; c < 3; ++c) sum[c] += image.at(x * f + dx, y * f + dy)[c];
            out.at(x, y) = {float(sum[0] / n), float(sum[1] / n), float(sum[2] / n)};
        }
    return out;
}

/// A picture of display values.
std::string displayPictureUri(const FloatImage& display) { return pngDataUri(encodePng(toRgb8(scaledDown(display)))); }

std::string linearPictureUri(const FloatImage& linear) { return displayPictureUri(linearToDisplay(linear, ocioConfigPath())); }

/// The beauty and the error.Y plane (empty when the file has none) of an EXR.
struct ImageWithError {
    FloatImage image;
    std::vector<float> error;
};

ImageWithError readWithError(const std::string& path) {
    ImageWithError out{readExr(path), {}};
    for (NamedChannel& c : readExrChannels(path).channels)
        if (c.name == "error.Y") out.error = std::move(c.values);
    return out;
}

FloatImage absoluteDifference(const FloatImage& a, const FloatImage& b) {
    FloatImage d(a.width, a.height);
    for (size_t p = 0; p < d.pixels.size(); ++p) {
        const Rgb diff = a.pixels[p] - b.pixels[p];
        d.pixels[p] = Rgb(std::abs(diff.r), std::abs(diff.g), std::abs(diff.b)) * float(kDifferenceGain);
    }
    return d;
}

}  // namespace

std::string pngDataUri(const std::string& pngBytes) {
    std::string base64(4 * ((pngBytes.size() + 2) / 3) + 1, '\0');
    const int n = EVP_EncodeBlock(reinterpret_cast<unsigned char*>(base64.data()),
                                  reinterpret_cast<const unsigned char*>(pngBytes.data()), int(pngBytes.size()));
    base64.resize(size_t(n));
    return "data:image/png;base64," + base64;
}

std::string thumbnailUri(const FloatImage& linear) { return linearPictureUri(linear); }

ComparisonPictures comparisonPictures(const std::string& renderExr, const std::string& referenceExr) {
    const ImageWithError render = readWithError(renderExr), reference = readWithError(referenceExr);
    const FloatImage &a = render.image, &b = reference.image;
    if (a.width != b.width || a.height != b.height)
        throw std::runtime_error("the render is " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                                 ", its reference '" + referenceExr + "' " + std::to_string(b.width) + "x" +
                                 std::to_string(b.height));
    ComparisonPictures out;
    out.render = linearPictureUri(a);
    out.reference = linearPictureUri(b);
    out.difference = linearPictureUri(absoluteDifference(a, b));
    const FloatImage scaled = scaledDown(a);
    out.width = scaled.width;
    out.height = scaled.height;
    out.referenceHasError = !reference.error.empty();
    if (render.error.empty()) return out;
    FloatImage map(a.width, a.height);
    size_t beyond3 = 0;
    for (size_t p = 0; p < map.pixels.size(); ++p) {
        const double e2 = double(render.error[p]) * render.error[p] +
                          (reference.error.empty() ? 0.0 : double(reference.error[p]) * reference.error[p]);
        const double d = double(luminance(a.pixels[p])) - luminance(b.pixels[p]);
        const double z = d == 0 ? 0 : d / std::sqrt(e2);  // d != 0 with e2 = 0: +-inf, off the scale
        map.pixels[p] = errorColour(z);
        beyond3 += std::abs(z) > 3;
    }
    out.shareBeyond3 = double(beyond3) / double(map.pixels.size());
    out.errorMap = displayPictureUri(map);
    return out;
}

std::string errorMapGradientCss() {
    std::string css = "linear-gradient(to right";
    for (int i = 0; i < kErrorStops; ++i) {
        char stop[64];
        const Rgb& c = kErrorColours[i];
        std::snprintf(stop, sizeof stop, ", rgb(%d,%d,%d) %d%%", int(std::lround(255 * c.r)), int(std::lround(255 * c.g)),
                      int(std::lround(255 * c.b)), 100 * i / (kErrorStops - 1));
        css += stop;
    }
    return css + ")";
}

namespace {

/// Pictures made otherwise (another scale, other colours) have another version.
constexpr int kPicturesVersion = 1;

/// What the pictures were made from: each file's path, size and time of change
/// (the images and the OpenColorIO config), and how.
std::string sourcesKey(const std::vector<std::string>& paths) {
    std::string key = "version " + std::to_string(kPicturesVersion) + "; ";
    for (const std::string& path : paths) {
        std::error_code ec;
        const auto size = std::filesystem::file_size(path, ec);
        const auto time = std::filesystem::last_write_time(path, ec).time_since_epoch().count();
        key += path + " " + std::to_string(ec ? 0 : size) + " " + std::to_string(ec ? 0 : time) + "; ";
    }
    return key;
}

nlohmann::json toJson(const JobPictures& p) {
    nlohmann::json j = {{"thumbnail", p.thumbnail}, {"problem", p.problem}};
    if (const auto& c = p.comparison)
        j["comparison"] = {{"render", c->render}, {"reference", c->reference}, {"difference", c->difference},
                           {"error_map", c->errorMap}, {"width", c->width}, {"height", c->height},
                           {"share_beyond_3", c->shareBeyond3}, {"reference_has_error", c->referenceHasError}};
    return j;
}

JobPictures fromJson(const nlohmann::json& j) {
    JobPictures p{j.at("thumbnail"), std::nullopt, j.at("problem")};
    if (j.contains("comparison")) {
        const nlohmann::json& c = j["comparison"];
        p.comparison = ComparisonPictures{c.at("render"), c.at("reference"), c.at("difference"), c.at("error_map"),
                                          c.at("width"), c.at("height"), c.at("share_beyond_3"), c.at("reference_has_error")};
    }
    return p;
}

JobPictures makePictures(const std::string& renderExr, const std::string& referenceExr) {
    JobPictures p;
    try {
        if (!referenceExr.empty()) p.comparison = comparisonPictures(renderExr, referenceExr);
    } catch (const std::exception& e) {
        p.problem = e.what();
    }
    try {
        p.thumbnail = p.comparison ? p.comparison->render : thumbnailUri(readExr(renderExr));
    } catch (const std::exception& e) {
        p.problem = e.what();
    }
    return p;
}

}  // namespace

JobPictures jobPictures(const std::string& renderExr, const std::string& referenceExr, const std::string& cacheFile) {
    const std::string key = sourcesKey({renderExr, referenceExr, ocioConfigPath()});
    if (const auto text = readFileText(cacheFile)) {
        try {
            const nlohmann::json j = nlohmann::json::parse(*text);
            if (j.at("key") == key) return fromJson(j);
        } catch (const std::exception&) {  // a cache of another version, or cut short: made again
        }
    }
    // A failure is kept too: the key changes with the files that caused it.
    JobPictures pictures = makePictures(renderExr, referenceExr);
    nlohmann::json j = toJson(pictures);
    j["key"] = key;
    try {
        writeTextFileAtomically(cacheFile, j.dump());
    } catch (const std::exception&) {  // no cache: the pictures are made again next time
    }
    return pictures;
}

}  // namespace spbpm
