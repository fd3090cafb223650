// The image reader's loadable module: OpenImageIO's ImageInput, whatever the
// format (see image_module.h for why it is a module).
#include <OpenImageIO/imageio.h>
#include "textures/image_module.h"

extern "C" bool spbpm_read_image(const char* path, std::size_t maxTexels, spbpm::DecodedImage* image, std::string* error) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        *error = OIIO::geterror();
        return false;
    }
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
        *error = "it holds no pixels";
        return false;
    }
    const std::size_t count = std::size_t(spec.width) * std::size_t(spec.height);
    if (count > maxTexels) {
        *error = "it has more than " + std::to_string(maxTexels) + " pixels";
        return false;
    }
    image->width = spec.width;
    image->height = spec.height;
    image->colour = spec.nchannels >= 3;
    image->floatingPoint = spec.format.is_floating_point();
    image->texels.resize(count);
    // R, G and B straight into the texels (Rgb is three floats); grey into its first channel.
    static_assert(sizeof(spbpm::Rgb) == 3 * sizeof(float));
    const OIIO::stride_t texel = sizeof(spbpm::Rgb);
    if (!in->read_image(0, 0, 0, image->colour ? 3 : 1, OIIO::TypeDesc::FLOAT, image->texels.data(), texel)) {
        *error = in->geterror();
        return false;
    }
    return true;
}
