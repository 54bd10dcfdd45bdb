#pragma once
// Files that tests write for the loaders to read: fresh temporary directories, text files and
// small images (one place for the OpenImageIO boilerplate the image, texture and light tests
// share).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "viscache/scene/image.h"

namespace viscache::test {

/// A new, empty directory `viscache_<name>_<pid>` under GoogleTest's temp folder (emptied if
/// an earlier run left it behind), removed when the process's tests have all passed. The pid
/// keeps parallel CTest processes apart; `name` keeps tests of one process apart.
std::filesystem::path freshTempDir(const std::string& name);

/// freshTempDir named after the running test (`<suite>_<test>`), for fixtures.
std::filesystem::path freshTempDirForCurrentTest();

/// Writes `text` to `path` byte for byte, creating its parent directories.
void writeTextFile(const std::filesystem::path& path, const std::string& text);

/// Writes `image` as linear float RGB through viscache::writeImage (the renderer's own
/// writer; .exr, .pfm or .hdr by extension). Throws Error if it cannot be written.
void writeRgbImage(const std::string& path, const Image& image);

/// Writes raw `values` (w * h * nc, row 0 = top) with OpenImageIO in the format given by the
/// extension, for what writeImage does not produce: grey or alpha channels, and 8-bit values
/// stored exactly as given (no sRGB encoding). Throws std::runtime_error on failure.
void writeRawImage(const std::string& path, int w, int h, int nc,
                   const std::vector<uint8_t>& values);
/// writeRawImage with float values (stored as 32-bit float).
void writeRawImage(const std::string& path, int w, int h, int nc,
                   const std::vector<float>& values);

/// An image of w x h pixels with pixel (x, y) = f(x, y) (row 0 = top).
template <typename F>
Image makeImage(int w, int h, F&& f) {
    Image img;
    img.width = w;
    img.height = h;
    img.pixels.resize(size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img.at(x, y) = f(x, y);
    return img;
}

}  // namespace viscache::test
