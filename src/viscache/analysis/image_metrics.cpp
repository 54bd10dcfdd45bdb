#include "viscache/analysis/image_metrics.h"

#include <cmath>
#include <string>

#include "viscache/util/error.h"

namespace viscache {

Image boxDownsample(const Image& image, int factor) {
    if (factor <= 0 || image.width % factor != 0 || image.height % factor != 0)
        throw Error("cannot box-filter a " + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + " image by a factor of " +
                    std::to_string(factor));
    Image out;
    out.width = image.width / factor;
    out.height = image.height / factor;
    out.pixels.assign(size_t(out.width) * out.height, Color());
    const float norm = 1.0f / float(factor * factor);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            double s[3] = {0, 0, 0};
            for (int dy = 0; dy < factor; ++dy)
                for (int dx = 0; dx < factor; ++dx) {
                    const Color& c = image.at(x * factor + dx, y * factor + dy);
                    for (int k = 0; k < 3; ++k) s[k] += c[k];
                }
            out.at(x, y) = Color(float(s[0]), float(s[1]), float(s[2])) * norm;
        }
    return out;
}

Image cropToMultiple(const Image& image, int factor) {
    if (factor <= 0 || image.width < factor || image.height < factor)
        throw Error("cannot cut " + std::to_string(factor) + "x" + std::to_string(factor) +
                    " blocks from a " + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + " image");
    Image out;
    out.width = image.width / factor * factor;
    out.height = image.height / factor * factor;
    out.pixels.reserve(size_t(out.width) * out.height);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) out.pixels.push_back(image.at(x, y));
    return out;
}

ImageErrors compareBlockMeans(const Image& image, const Image& reference, int block) {
    if (image.width != reference.width || image.height != reference.height)
        throw Error("block means need images of one size: " + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + " and " + std::to_string(reference.width) +
                    "x" + std::to_string(reference.height));
    return compareImages(boxDownsample(cropToMultiple(image, block), block),
                         boxDownsample(cropToMultiple(reference, block), block));
}

namespace {

int scaleFactor(int large, int small) { return small > 0 && large % small == 0 ? large / small : 0; }

}  // namespace

ImageErrors compareImages(const Image& imageIn, const Image& referenceIn, float clampAt) {
    const Image* image = &imageIn;
    const Image* reference = &referenceIn;
    Image scaled;
    if (image->width != reference->width || image->height != reference->height) {
        bool imageLarger = image->width > reference->width;
        const Image& large = imageLarger ? *image : *reference;
        const Image& small = imageLarger ? *reference : *image;
        int fx = scaleFactor(large.width, small.width), fy = scaleFactor(large.height, small.height);
        if (fx == 0 || fx != fy)
            throw Error("image sizes " + std::to_string(image->width) + "x" +
                        std::to_string(image->height) + " and " +
                        std::to_string(reference->width) + "x" +
                        std::to_string(reference->height) +
                        " differ by no common integer factor");
        scaled = boxDownsample(large, fx);
        (imageLarger ? image : reference) = &scaled;
    }
    ImageErrors e;
    double rel = 0, sq = 0, meanA[3] = {0, 0, 0}, meanB[3] = {0, 0, 0};
    const size_t n = image->pixels.size();
    for (size_t i = 0; i < n; ++i) {
        Color a = image->pixels[i], b = reference->pixels[i];
        if (!a.isFinite()) {
            ++e.nonFinite;
            a = Color();
        }
        for (int k = 0; k < 3; ++k) {
            float va = a[k], vb = std::isfinite(b[k]) ? b[k] : 0.0f;
            if (clampAt > 0) {
                va = clamp(va, 0.0f, clampAt);
                vb = clamp(vb, 0.0f, clampAt);
            }
            double d = double(va) - vb;
            rel += d * d / (double(vb) * vb + 0.01);
            sq += d * d;
            meanA[k] += va;
            meanB[k] += vb;
        }
    }
    const double count = double(n) * 3.0;
    e.relMse = n ? rel / count : 0.0;
    e.rmse = n ? std::sqrt(sq / count) : 0.0;
    for (int k = 0; k < 3; ++k) {
        e.meanImage[k] = n ? float(meanA[k] / double(n)) : 0.0f;
        e.meanReference[k] = n ? float(meanB[k] / double(n)) : 0.0f;
    }
    return e;
}

}  // namespace viscache
