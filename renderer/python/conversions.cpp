// What the parts of the module share: images to and from NumPy, and settings
// layers from keyword arguments.
#include <cstring>
#include "python/bindings.h"

namespace spbpm::python {

py::array_t<float> toArray(const FloatImage& image) {
    static_assert(sizeof(Rgb) == 3 * sizeof(float));
    py::array_t<float> array({py::ssize_t(image.height), py::ssize_t(image.width), py::ssize_t(3)});
    std::memcpy(array.mutable_data(), image.pixels.data(), image.pixels.size() * sizeof(Rgb));
    return array;
}

py::array_t<float> toArray(const std::vector<float>& plane, int width, int height) {
    py::array_t<float> array({py::ssize_t(height), py::ssize_t(width)});
    std::memcpy(array.mutable_data(), plane.data(), plane.size() * sizeof(float));
    return array;
}

FloatImage toImage(const py::array& array, const std::string& what) {
    const auto values = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(array);
    if (!values || values.ndim() != 3 || values.shape(2) != 3 || values.shape(0) < 1 || values.shape(1) < 1)
        throw std::invalid_argument(what + ": expected an H x W x 3 array of numbers");
    FloatImage image(int(values.shape(1)), int(values.shape(0)));
    std::memcpy(image.pixels.data(), values.data(), image.pixels.size() * sizeof(Rgb));
    return image;
}

SceneNode settingsLayer(const py::kwargs& values, const std::string& source) {
    const SourcePosition here{std::make_shared<const std::string>(source)};
    // NumPy's scalars are numbers.Integral and numbers.Real too.
    const py::module_ numbers = py::module_::import("numbers"), numpy = py::module_::import("numpy");
    auto scalar = [&](const py::handle& item) {
        const py::object value = py::reinterpret_borrow<py::object>(item);
        std::string text;
        if (py::isinstance<py::bool_>(value) || py::isinstance(value, numpy.attr("bool_")))
            text = py::bool_(value) ? "true" : "false";
        else if (py::isinstance(value, numbers.attr("Integral")))
            text = py::str(py::int_(value));
        else if (py::isinstance(value, numbers.attr("Real")))
            text = py::repr(py::float_(value));  // the shortest text that reads back as the same double
        else
            text = py::str(value);
        return SceneValue::scalar(text, here);
    };
    SceneValue layer = SceneValue::map(here);
    for (const auto& [key, value] : values) {
        if (value.is_none()) continue;
        if (!py::isinstance<py::list>(value) && !py::isinstance<py::tuple>(value)) {
            layer.add(key.cast<std::string>(), scalar(value));
            continue;
        }
        SceneValue& list = layer.add(key.cast<std::string>(), SceneValue::list(here));
        for (const py::handle item : value) list.items.push_back(scalar(item));
    }
    return SceneNode(std::move(layer));
}

}  // namespace spbpm::python
