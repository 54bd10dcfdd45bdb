#include "viscache/scene/image.h"

#include <OpenImageIO/imageio.h>

#include <filesystem>

#include "viscache/util/memory.h"

namespace viscache {

namespace {
float srgbDecode(float v) {
    return v <= 0.04045f ? v * (1 / 12.92f) : std::pow((v + 0.055f) * (1 / 1.055f), 2.4f);
}
}  // namespace

Image loadImage(const std::string& path, bool srgbToLinear, const SourceLocation& where) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw MissingFileError(where, path);
    auto fail = [&](const std::string& why) -> Error {
        std::string prefix = where.file.empty() && where.line == 0 ? "" : where.toString() + ": ";
        return Error(prefix + "cannot read image '" + path + "': " + why);
    };
    if (std::filesystem::is_directory(path, ec)) throw fail("is a directory");
    // pbrt ignores alpha: ask for the stored colour, not colour premultiplied by alpha.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) throw fail(OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    int w = spec.width, h = spec.height, nc = spec.nchannels;
    if (w <= 0 || h <= 0 || nc <= 0) throw fail("empty image");
    // The header's size, before it is allocated: float channels, then the RGB image.
    requireMemory(double(w) * double(h) * (double(nc) * sizeof(float) + sizeof(Color)),
                  (where.line > 0 ? where.toString() + ": " : std::string()) + "image '" + path +
                      "' of " + std::to_string(w) + "x" + std::to_string(h) + " pixels");
    std::vector<float> data(size_t(w) * h * nc);
    // read_image returns scanlines top to bottom for every format, PFM included (OIIO flips
    // PFM's bottom-to-top storage itself; ImageTest.PfmRowZeroIsTop checks this).
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, data.data())) {
        std::string msg = in->geterror();
        throw fail(msg.empty() ? OIIO::geterror() : msg);
    }
    in->close();

    Image image;
    image.width = w;
    image.height = h;
    image.pixels.resize(size_t(w) * h);
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        const float* p = &data[i * nc];
        // 1 or 2 channels (grey, grey + alpha) give grey; 3 or more take RGB, dropping alpha.
        Color c = nc >= 3 ? Color(p[0], p[1], p[2]) : Color(p[0]);
        if (srgbToLinear) c = Color(srgbDecode(c.r), srgbDecode(c.g), srgbDecode(c.b));
        image.pixels[i] = c;
    }
    return image;
}

}  // namespace viscache
