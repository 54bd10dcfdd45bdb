#include "support/temp_files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include <fstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "viscache/render/film.h"

namespace viscache::test {

namespace fs = std::filesystem;

namespace {

/// Removes the directories that freshTempDir made once the process's tests have run, unless
/// one failed (then they stay for a look). Every run of the suite otherwise left 25 MB
/// behind in the temp folder, one set per CTest process.
class TempDirCleanup : public testing::Environment {
public:
    void add(const fs::path& dir) { m_dirs.push_back(dir); }
    void TearDown() override {
        if (!testing::UnitTest::GetInstance()->Passed()) return;
        std::error_code ignored;
        for (const fs::path& dir : m_dirs) fs::remove_all(dir, ignored);
    }

private:
    std::vector<fs::path> m_dirs;
};

TempDirCleanup& tempDirCleanup() {
    // GoogleTest owns and deletes the environment.
    static TempDirCleanup* cleanup = static_cast<TempDirCleanup*>(
        testing::AddGlobalTestEnvironment(new TempDirCleanup));
    return *cleanup;
}

}  // namespace

fs::path freshTempDir(const std::string& name) {
    fs::path dir = fs::path(testing::TempDir()) /
                   ("viscache_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    tempDirCleanup().add(dir);
    return dir;
}

fs::path freshTempDirForCurrentTest() {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    return freshTempDir(std::string(info->test_suite_name()) + "_" + info->name());
}

void writeTextFile(const fs::path& path, const std::string& text) {
    if (path.has_parent_path()) fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << text;
}

void writeRgbImage(const std::string& path, const Image& image) { writeImage(image, path); }

namespace {
void writeOiio(const std::string& path, int w, int h, int nc, size_t count, OIIO::TypeDesc type,
               const void* data) {
    if (count != size_t(w) * h * nc)
        throw std::invalid_argument(path + ": " + std::to_string(count) + " values for " +
                                    std::to_string(w) + "x" + std::to_string(h) + "x" +
                                    std::to_string(nc));
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw std::runtime_error(path + ": " + OIIO::geterror());
    OIIO::ImageSpec spec(w, h, nc, type);
    if (!out->open(path, spec) || !out->write_image(type, data) || !out->close())
        throw std::runtime_error(path + ": " + out->geterror());
}
}  // namespace

void writeRawImage(const std::string& path, int w, int h, int nc,
                   const std::vector<uint8_t>& values) {
    writeOiio(path, w, h, nc, values.size(), OIIO::TypeDesc::UINT8, values.data());
}

void writeRawImage(const std::string& path, int w, int h, int nc,
                   const std::vector<float>& values) {
    writeOiio(path, w, h, nc, values.size(), OIIO::TypeDesc::FLOAT, values.data());
}

}  // namespace viscache::test
