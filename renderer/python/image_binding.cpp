// spbpm.read_exr, write_exr and compare: EXR files with all their layers, and
// the accuracy metric, on arrays or files.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <map>
#include "film/accuracy.h"
#include "output/exr.h"
#include "python/bindings.h"

namespace spbpm::python {
namespace {

/// "direct.R" is channel R of layer "direct"; "R" of the beauty, layer "".
std::pair<std::string, std::string> layerAndChannel(const std::string& name) {
    const auto dot = name.rfind('.');
    return dot == std::string::npos ? std::pair{std::string(), name} : std::pair{name.substr(0, dot), name.substr(dot + 1)};
}

/// The layers of an EXR: each with channels R, G and B as an H x W x 3 array
/// (the beauty as ""), every other channel (an alpha, "error.Y") as an H x W
/// array by its full name.
py::dict readExrLayers(const std::filesystem::path& path) {
    const ExrChannels exr = [&] {
        py::gil_scoped_release unlocked;
        return readExrChannels(path.string());
    }();
    std::map<std::string, std::map<std::string, const NamedChannel*>> byLayer;
    for (const NamedChannel& c : exr.channels) {
        const auto [layer, channel] = layerAndChannel(c.name);
        byLayer[layer][channel] = &c;
    }
    py::dict layers;
    const size_t count = size_t(exr.width) * exr.height;
    for (auto& [layer, channels] : byLayer) {
        if (channels.count("R") && channels.count("G") && channels.count("B")) {
            py::array_t<float> array({py::ssize_t(exr.height), py::ssize_t(exr.width), py::ssize_t(3)});
            float* out = array.mutable_data();
            for (int k = 0; k < 3; ++k) {
                const std::string name(1, "RGB"[k]);
                const std::vector<float>& values = channels.at(name)->values;
                for (size_t i = 0; i < count; ++i) out[3 * i + size_t(k)] = values[i];
                channels.erase(name);
            }
            layers[py::str(layer)] = array;
        }
        for (const auto& [channel, c] : channels) layers[py::str(c->name)] = toArray(c->values, exr.width, exr.height);
    }
    return layers;
}

/// An extra plane or RGB layer of write_exr, as the EXR's channels.
void addChannels(std::vector<NamedChannel>& channels, const std::string& name, const py::array& array, int width, int height) {
    auto requireSize = [&](py::ssize_t w, py::ssize_t h) {
        if (w != width || h != height)
            throw std::invalid_argument("write_exr: layer '" + name + "' is " + std::to_string(w) + "x" + std::to_string(h) +
                                        ", the image " + std::to_string(width) + "x" + std::to_string(height));
    };
    const auto values = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(array);
    if (values && values.ndim() == 2) {
        requireSize(values.shape(1), values.shape(0));
        channels.push_back({name, std::vector<float>(values.data(), values.data() + size_t(width) * height)});
        return;
    }
    const FloatImage layer = toImage(array, "write_exr: layer '" + name + "'");
    requireSize(layer.width, layer.height);
    appendLayerChannels(channels, name, layer);
}

void writeExrLayers(const std::filesystem::path& path, const py::array& image, const py::dict& layers) {
    const FloatImage beauty = toImage(image, "write_exr: image");
    std::vector<NamedChannel> channels;
    for (const auto& [name, array] : layers)
        addChannels(channels, name.cast<std::string>(), py::array::ensure(array), beauty.width, beauty.height);
    py::gil_scoped_release unlocked;
    writeExr(path.string(), beauty, channels);
}

/// An array, or the path of an EXR.
FloatImage imageOf(const py::object& image, const std::string& what) {
    if (py::isinstance<py::str>(image) || py::hasattr(image, "__fspath__")) {
        const std::string path = py::str(py::module_::import("os").attr("fspath")(image));
        py::gil_scoped_release unlocked;
        return readExr(path);
    }
    return toImage(py::array::ensure(image), what);
}

struct Comparison {
    double relativeRmsError = 0, meanLuminanceRatio = 0;
};

Comparison compare(const py::object& image, const py::object& reference) {
    const FloatImage estimate = imageOf(image, "compare: image"), truth = imageOf(reference, "compare: reference");
    return {relativeRmsError(estimate, truth), meanLuminance(estimate) / meanLuminance(truth)};
}

}  // namespace

void bindImages(py::module_& m) {
    m.def("read_exr", &readExrLayers, py::arg("path"),
          R"(Every layer of an EXR: the beauty (R, G, B) as "", each layer with channels R, G
and B by its name ("direct", ...) as H x W x 3 float32 arrays, and any other
channel by its full name ("error.Y") as an H x W array.)");
    m.def(
        "exr_metadata",
        [](const std::filesystem::path& path) {
            const ExrMetadata metadata = [&] {
                py::gil_scoped_release unlocked;
                return readExrMetadata(path.string());
            }();
            py::dict d;
            for (const auto& [name, value] : metadata.strings) d[py::str(name)] = py::bytes(value).attr("decode")("utf-8", "replace");
            for (const auto& [name, value] : metadata.numbers) d[py::str(name)] = value;
            return d;
        },
        py::arg("path"),
        R"(The string and number attributes of an EXR's header, by name: a render's
provenance ("spbpm:version", "spbpm:commit", "spbpm:commandLine", "spbpm:scene",
"spbpm:sceneSha256", "spbpm:files", "spbpm:settings", ...) among them.)");
    m.def("write_exr", &writeExrLayers, py::arg("path"), py::arg("image"), py::arg("layers") = py::dict(),
          R"(Writes image (H x W x 3) as R, G, B, and each of layers: an H x W x 3 array as
NAME.R, NAME.G, NAME.B, an H x W array as one channel NAME ("error.Y"). Float32,
ZIP-compressed, written atomically.)");

    py::class_<Comparison>(m, "Comparison", "The accuracy metric of an image against a reference.")
        .def_readonly("relative_rms_error", &Comparison::relativeRmsError,
                      "sqrt(mean over pixels of (Y - Yref)^2 / (Yref^2 + eps^2)), eps = 0.01 mean(Yref).")
        .def_readonly("mean_luminance_ratio", &Comparison::meanLuminanceRatio, "mean(Y) / mean(Yref).")
        .def("__float__", [](const Comparison& c) { return c.relativeRmsError; })
        .def("__repr__", [](const Comparison& c) {
            return "Comparison(relative_rms_error=" + py::repr(py::float_(c.relativeRmsError)).cast<std::string>() +
                   ", mean_luminance_ratio=" + py::repr(py::float_(c.meanLuminanceRatio)).cast<std::string>() + ")";
        });
    m.def("compare", &compare, py::arg("image"), py::arg("reference"),
          "The accuracy metric (as `spbpm compare`) of image against reference: each an H x W x 3 array or an EXR's path.");
}

}  // namespace spbpm::python
