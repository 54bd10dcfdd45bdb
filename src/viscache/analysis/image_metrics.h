#pragma once
// Image error metrics against a reference (SPEC 9): relMSE, RMSE and channel means.

#include "viscache/scene/image.h"

namespace viscache {

/// Errors of an image against a reference of the same size.
struct ImageErrors {
    double relMse = 0;     ///< mean over pixels and channels of (a-b)^2 / (b^2 + 0.01)
    double rmse = 0;       ///< sqrt of the mean of (a-b)^2
    Color meanImage;       ///< per-channel mean of the image
    Color meanReference;   ///< per-channel mean of the reference
    long nonFinite = 0;    ///< pixels of the image with NaN or infinite values (counted as 0)
};

/// Compares `image` with `reference`. If their sizes differ, the larger one is box-filtered
/// down by the integer factor that maps it onto the smaller (an Error if there is none).
/// `clampAt` > 0 clamps both images' values to [0, clampAt] first (tone-mapped comparisons).
ImageErrors compareImages(const Image& image, const Image& reference, float clampAt = 0.0f);

/// Averages `factor` x `factor` blocks (width and height must be divisible by it).
Image boxDownsample(const Image& image, int factor);

/// The top-left part of `image` whose sides are multiples of `factor` (an Error if the
/// image is smaller than one block).
Image cropToMultiple(const Image& image, int factor);

/// compareImages on `block` x `block` means of both images (each first cropped to whole
/// blocks): averaging divides the noise's variance by block^2 and leaves the bias, so
/// this separates a biased method's error from its noise (`viscache diff --blocks`).
/// The images must have the same size.
ImageErrors compareBlockMeans(const Image& image, const Image& reference, int block);

}  // namespace viscache
