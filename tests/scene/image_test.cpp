// Image loading through OpenImageIO: channel handling, sRGB decode, PFM orientation, errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/temp_files.h"
#include "viscache/scene/image.h"
#include "viscache/scene/image_cache.h"

namespace viscache {
namespace {

namespace fs = std::filesystem;

/// A fresh directory for each test, removed at its end.
class ImageTest : public ::testing::Test {
protected:
    void SetUp() override { m_dir = test::freshTempDirForCurrentTest(); }
    void TearDown() override { fs::remove_all(m_dir); }
    std::string path(const std::string& name) const { return (m_dir / name).string(); }
    fs::path m_dir;
};

TEST_F(ImageTest, ReadsRgbExrExactly) {
    std::vector<float> v = {0.1f, 0.2f, 0.3f, 1.5f, 2.5f, 3.5f};
    test::writeRawImage(path("a.exr"), 2, 1, 3, v);
    Image img = loadImage(path("a.exr"), false);
    ASSERT_EQ(img.width, 2);
    ASSERT_EQ(img.height, 1);
    EXPECT_FLOAT_EQ(img.at(1, 0).g, 2.5f);
    EXPECT_FLOAT_EQ(img.at(0, 0).b, 0.3f);
}

TEST_F(ImageTest, GreyBecomesRgbAndAlphaIsDropped) {
    test::writeRawImage(path("g.png"), 1, 2, 1, std::vector<uint8_t>{255, 0});
    Image g = loadImage(path("g.png"), false);
    EXPECT_EQ(g.at(0, 0), Color(1.0f));
    EXPECT_EQ(g.at(0, 1), Color(0.0f));
    test::writeRawImage(path("a.png"), 1, 1, 4, std::vector<uint8_t>{255, 0, 255, 10});
    Image a = loadImage(path("a.png"), false);
    EXPECT_EQ(a.at(0, 0), Color(1, 0, 1));
}

TEST_F(ImageTest, SrgbDecode) {
    test::writeRawImage(path("s.png"), 1, 1, 3, std::vector<uint8_t>{128, 255, 10});
    Image raw = loadImage(path("s.png"), false);
    Image lin = loadImage(path("s.png"), true);
    EXPECT_NEAR(raw.at(0, 0).r, 128 / 255.0f, 1e-6f);
    // sRGB: 128 -> 0.2158, 255 -> 1, 10 -> 10/255/12.92 (linear segment).
    EXPECT_NEAR(lin.at(0, 0).r, 0.21586f, 1e-4f);
    EXPECT_NEAR(lin.at(0, 0).g, 1.0f, 1e-6f);
    EXPECT_NEAR(lin.at(0, 0).b, 10 / 255.0f / 12.92f, 1e-6f);
}

// PFM stores scanlines bottom to top. Written by hand (not by OIIO) so the test does not
// depend on OIIO being self-consistent: the last row in the file is the image's top.
TEST_F(ImageTest, PfmRowZeroIsTop) {
    {
        std::ofstream f(path("t.pfm"), std::ios::binary);
        f << "PF\n1 2\n-1.0\n";  // negative scale: little-endian
        const float bottom[3] = {0, 0, 0}, top[3] = {7, 8, 9};
        f.write(reinterpret_cast<const char*>(bottom), sizeof bottom);
        f.write(reinterpret_cast<const char*>(top), sizeof top);
    }
    Image img = loadImage(path("t.pfm"), false);
    ASSERT_EQ(img.height, 2);
    EXPECT_EQ(img.at(0, 0), Color(7, 8, 9));
    EXPECT_EQ(img.at(0, 1), Color(0, 0, 0));
}

TEST_F(ImageTest, MissingFileThrowsMissingFileErrorWithPath) {
    std::string p = path("nope.png");
    try {
        loadImage(p, false);
        FAIL() << "no exception";
    } catch (const MissingFileError& e) {
        EXPECT_EQ(e.path(), p);
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos);
    }
}

TEST_F(ImageTest, DirectoryOrGarbageThrowsErrorNamingTheFile) {
    fs::create_directories(path("dir.png"));
    try {
        loadImage(path("dir.png"), false);
        FAIL() << "no exception";
    } catch (const MissingFileError&) {
        FAIL() << "a directory exists: not a missing file";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("dir.png"), std::string::npos) << e.what();
    }
    std::ofstream(path("junk.png")) << "not an image";
    try {
        loadImage(path("junk.png"), false, SourceLocation{"scene.pbrt", 3, 4});
        FAIL() << "no exception";
    } catch (const Error& e) {
        std::string msg = e.what();
        EXPECT_NE(msg.find("junk.png"), std::string::npos) << msg;
        EXPECT_NE(msg.find("scene.pbrt:3:4"), std::string::npos) << msg;
    }
}

TEST_F(ImageTest, SharedLoadsReturnOneImage) {
    test::writeRawImage(path("c.exr"), 1, 1, 3, std::vector<float>{1, 2, 3});
    auto a = loadImageShared(path("c.exr"), false);
    auto b = loadImageShared(path("c.exr"), false);
    auto c = loadImageShared(path("c.exr"), true);
    EXPECT_EQ(a.get(), b.get());
    EXPECT_NE(a.get(), c.get());
}

}  // namespace
}  // namespace viscache
