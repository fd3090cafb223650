#include "output/exr.h"

#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFloatAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <cstddef>
#include <set>
#include <stdexcept>

#include "output/atomic_file.h"

namespace spbpm {

namespace {

constexpr const char* kRgbNames[3] = {"R", "G", "B"};

// Slice over component c of the interleaved Rgb pixels covering `window`.
Imf::Slice rgbSlice(const Rgb* pixels, int c, const Imath::Box2i& window) {
    constexpr size_t offsets[3] = {offsetof(Rgb, r), offsetof(Rgb, g), offsetof(Rgb, b)};
    const size_t width = size_t(window.max.x - window.min.x + 1);
    return Imf::Slice::Make(Imf::FLOAT, reinterpret_cast<const char*>(pixels) + offsets[c],
                            window, sizeof(Rgb), sizeof(Rgb) * width);
}

// Throws if the beauty and extra planes do not make one well-formed image.
void checkWritable(const FloatImage& beauty, const std::vector<NamedChannel>& extra) {
    const size_t count = size_t(beauty.width) * beauty.height;
    if (beauty.width <= 0 || beauty.height <= 0 || beauty.pixels.size() != count)
        throw std::runtime_error("image is empty or its pixel count does not match its size");
    std::set<std::string> names(std::begin(kRgbNames), std::end(kRgbNames));
    for (const NamedChannel& c : extra) {
        if (c.name.empty() || !names.insert(c.name).second)
            throw std::runtime_error("channel name '" + c.name + "' is empty or repeated");
        if (c.values.size() != count)
            throw std::runtime_error("channel '" + c.name + "' holds " +
                                     std::to_string(c.values.size()) + " values, not " +
                                     std::to_string(count));
    }
}

/// Runs read on the open file; any failure becomes one error naming the file.
template <typename Read>
auto readingExr(const std::string& path, Read read) {
    try {
        Imf::InputFile file(path.c_str());
        return read(file);
    } catch (const std::exception& e) {
        throw std::runtime_error("cannot read EXR '" + path + "': " + e.what());
    }
}

}  // namespace

void appendLayerChannels(std::vector<NamedChannel>& channels, const std::string& layer, const FloatImage& image) {
    for (int k = 0; k < 3; ++k) {
        NamedChannel& plane = channels.emplace_back(NamedChannel{layer + "." + kRgbNames[k], std::vector<float>(image.pixels.size())});
        for (size_t i = 0; i < image.pixels.size(); ++i) plane.values[i] = (&image.pixels[i].r)[k];
    }
}

void writeExr(const std::string& path, const FloatImage& beauty,
              const std::vector<NamedChannel>& extra, const ExrMetadata& metadata) {
    try {
        checkWritable(beauty, extra);
        Imf::Header header(beauty.width, beauty.height);
        header.compression() = Imf::ZIP_COMPRESSION;
        for (const auto& [name, value] : metadata.strings) header.insert(name, Imf::StringAttribute(value));
        for (const auto& [name, value] : metadata.numbers) header.insert(name, Imf::DoubleAttribute(value));
        const Imath::Box2i window = header.dataWindow();

        Imf::FrameBuffer frame;
        for (int c = 0; c < 3; ++c) {
            header.channels().insert(kRgbNames[c], Imf::Channel(Imf::FLOAT));
            frame.insert(kRgbNames[c], rgbSlice(beauty.pixels.data(), c, window));
        }
        for (const NamedChannel& ch : extra) {
            header.channels().insert(ch.name, Imf::Channel(Imf::FLOAT));
            frame.insert(ch.name, Imf::Slice::Make(Imf::FLOAT, ch.values.data(), window));
        }

        writeFileAtomically(path, [&](const std::string& tmpPath) {
            Imf::OutputFile file(tmpPath.c_str(), header);
            file.setFrameBuffer(frame);
            file.writePixels(beauty.height);
        });
    } catch (const std::exception& e) {
        throw std::runtime_error("cannot write EXR '" + path + "': " + e.what());
    }
}

FloatImage readExr(const std::string& path, const std::string& layer) {
    return readingExr(path, [&](Imf::InputFile& file) {
        const Imf::Header& header = file.header();
        std::string names[3];
        for (int c = 0; c < 3; ++c) {
            names[c] = layer.empty() ? kRgbNames[c] : layer + "." + kRgbNames[c];
            if (!header.channels().findChannel(names[c])) throw std::runtime_error("no channel " + names[c]);
        }

        const Imath::Box2i window = header.dataWindow();
        FloatImage image(window.max.x - window.min.x + 1, window.max.y - window.min.y + 1);
        Imf::FrameBuffer frame;
        for (int c = 0; c < 3; ++c)
            frame.insert(names[c], rgbSlice(image.pixels.data(), c, window));
        file.setFrameBuffer(frame);
        file.readPixels(window.min.y, window.max.y);
        return image;
    });
}

ExrMetadata readExrMetadata(const std::string& path) {
    return readingExr(path, [](Imf::InputFile& file) {
        ExrMetadata metadata;
        for (auto a = file.header().begin(); a != file.header().end(); ++a) {
            if (const auto* text = dynamic_cast<const Imf::StringAttribute*>(&a.attribute()))
                metadata.strings.emplace_back(a.name(), text->value());
            else if (const auto* number = dynamic_cast<const Imf::FloatAttribute*>(&a.attribute()))
                metadata.numbers.emplace_back(a.name(), number->value());
            else if (const auto* wide = dynamic_cast<const Imf::DoubleAttribute*>(&a.attribute()))
                metadata.numbers.emplace_back(a.name(), wide->value());
        }
        return metadata;
    });
}

ExrChannels readExrChannels(const std::string& path) {
    return readingExr(path, [](Imf::InputFile& file) {
        const Imath::Box2i window = file.header().dataWindow();
        ExrChannels exr{window.max.x - window.min.x + 1, window.max.y - window.min.y + 1, {}};
        for (auto c = file.header().channels().begin(); c != file.header().channels().end(); ++c)
            exr.channels.push_back({c.name(), std::vector<float>(size_t(exr.width) * exr.height)});
        Imf::FrameBuffer frame;
        for (NamedChannel& c : exr.channels) frame.insert(c.name, Imf::Slice::Make(Imf::FLOAT, c.values.data(), window));
        file.setFrameBuffer(frame);
        file.readPixels(window.min.y, window.max.y);
        return exr;
    });
}

}  // namespace spbpm
