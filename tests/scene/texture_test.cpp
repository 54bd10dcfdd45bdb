// Textures as uv functions: image maps (bilinear, v = 0 at the bottom, repeat, gamma),
// checkerboards, constants, scale, missing files and the parameter helpers.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/params.h"
#include "support/temp_files.h"
#include "viscache/scene/materials.h"
#include "viscache/scene/mix_material.h"
#include "viscache/scene/texture_factory.h"
#include "viscache/scene/textures.h"
#include "viscache/util/log.h"

namespace viscache {
namespace {

using test::numberParam;
using test::stringParam;
using test::boolParam;

namespace fs = std::filesystem;


class TextureImageTest : public ::testing::Test {
protected:
    void SetUp() override {
        m_dir = test::freshTempDirForCurrentTest();
        // 2 x 2 EXR, row 0 (top) = red 1, green 2; row 1 (bottom) = blue 3, white 4.
        const Color px[4] = {Color(1, 0, 0), Color(0, 2, 0), Color(0, 0, 3), Color(4)};
        test::writeRgbImage((m_dir / "t.exr").string(),
                            test::makeImage(2, 2, [&](int x, int y) { return px[2 * y + x]; }));
        m_ctx.directory = m_dir.string();
    }
    void TearDown() override { fs::remove_all(m_dir); }

    ColorTexturePtr imageMap(std::vector<Param> extra = {}) {
        ParamSet ps;
        ps.add(stringParam("string", "filename", "t.exr"));
        for (auto& p : extra) ps.add(p);
        return makeColorTexture("imagemap", ps, {}, m_ctx);
    }
    fs::path m_dir;
    LoadContext m_ctx;
};

void expectColor(Color a, Color b, float tol = 1e-5f) {
    EXPECT_NEAR(a.r, b.r, tol);
    EXPECT_NEAR(a.g, b.g, tol);
    EXPECT_NEAR(a.b, b.b, tol);
}

TEST_F(TextureImageTest, TexelCentresAndBottomRowAtVZero) {
    auto t = imageMap();
    // Texel centres: u = 0.25 / 0.75; v = 0.25 is the bottom row, v = 0.75 the top.
    expectColor(t->eval(Vec2(0.25f, 0.75f)), Color(1, 0, 0));
    expectColor(t->eval(Vec2(0.75f, 0.75f)), Color(0, 2, 0));
    expectColor(t->eval(Vec2(0.25f, 0.25f)), Color(0, 0, 3));
    expectColor(t->eval(Vec2(0.75f, 0.25f)), Color(4, 4, 4));
}

TEST_F(TextureImageTest, BilinearBetweenTexelsAndRepeatWrap) {
    auto t = imageMap();
    // Centre of the image: the mean of the four texels.
    expectColor(t->eval(Vec2(0.5f, 0.5f)), Color(5, 6, 7) * 0.25f);
    // Halfway between the two top texels.
    expectColor(t->eval(Vec2(0.5f, 0.75f)), Color(0.5f, 1, 0));
    // u = 0 lies between the last and first columns under repeat.
    expectColor(t->eval(Vec2(0.0f, 0.75f)), Color(0.5f, 1, 0));
    // Whole periods away: the same values.
    expectColor(t->eval(Vec2(3.25f, -1.25f)), Color(1, 0, 0), 1e-4f);
}

TEST_F(TextureImageTest, ScaleInvertAndUvTransform) {
    auto scaled = imageMap({numberParam("float", "scale", {0.5}), numberParam("float", "uscale", {0.5}),
                            numberParam("float", "udelta", {0.5})});
    // u = 0.5 maps to s = 0.75: the right column.
    expectColor(scaled->eval(Vec2(0.5f, 0.75f)), Color(0, 1, 0));
    auto inverted = imageMap({boolParam("invert", true)});
    expectColor(inverted->eval(Vec2(0.25f, 0.75f)), Color(0, 1, 1));
    expectColor(inverted->eval(Vec2(0.75f, 0.25f)), Color(0, 0, 0));  // clamped at 0
}

TEST_F(TextureImageTest, FloatImageAveragesChannels) {
    ParamSet ps;
    ps.add(stringParam("string", "filename", "t.exr"));
    auto t = makeFloatTexture("imagemap", ps, {}, m_ctx);
    EXPECT_NEAR(t->eval(Vec2(0.75f, 0.25f)), 4.0f, 1e-5f);
    EXPECT_NEAR(t->eval(Vec2(0.25f, 0.25f)), 1.0f, 1e-5f);
}

TEST_F(TextureImageTest, PngDefaultsToGammaDecode) {
    std::string p = (m_dir / "g.png").string();
    // Written raw: writeImage would sRGB-encode, and the test needs the stored byte 128.
    test::writeRawImage(p, 1, 1, 3, std::vector<uint8_t>{128, 128, 128});
    ParamSet ps;
    ps.add(stringParam("string", "filename", "g.png"));
    EXPECT_NEAR(makeColorTexture("imagemap", ps, {}, m_ctx)->eval(Vec2(0.5f, 0.5f)).r, 0.21586f,
                1e-4f);
    ParamSet raw;
    raw.add(stringParam("string", "filename", "g.png"));
    raw.add(boolParam("gamma", false));
    EXPECT_NEAR(makeColorTexture("imagemap", raw, {}, m_ctx)->eval(Vec2(0.5f, 0.5f)).r,
                128 / 255.0f, 1e-5f);
}

TEST_F(TextureImageTest, MissingImageThrowsNamingTheFile) {
    ParamSet ps;
    ps.add(stringParam("string", "filename", "missing.tga"));
    m_ctx.location = SourceLocation{"scene.pbrt", 12, 1};
    try {
        makeColorTexture("imagemap", ps, {}, m_ctx);
        FAIL() << "no exception";
    } catch (const MissingFileError& e) {
        EXPECT_NE(e.path().find("missing.tga"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("scene.pbrt:12"), std::string::npos) << e.what();
    }
}

TEST_F(TextureImageTest, IgnoreMissingWarnsAndFallsBackToGrey) {
    ParamSet ps;
    ps.add(stringParam("string", "filename", "missing.tga"));
    m_ctx.ignoreMissing = true;
    int before = warningCount();
    auto t = makeColorTexture("imagemap", ps, {}, m_ctx);
    EXPECT_EQ(warningCount(), before + 1);
    expectColor(t->eval(Vec2(0.3f, 0.9f)), Color(0.5f));
}

// The integrators compute a hit's uv footprint only where a material says one of its
// textures reads it: an image map anywhere below it, through composites and mixes.
TEST_F(TextureImageTest, FootprintFilteringIsKnownThroughCompositesAndMaterials) {
    const ColorTexturePtr image = imageMap();
    const ColorTexturePtr constant = std::make_shared<ConstantTexture<Color>>(Color(0.5f));
    const FloatTexturePtr noSigma = std::make_shared<ConstantTexture<float>>(0.0f);
    EXPECT_TRUE(image->filtersFootprint());
    EXPECT_FALSE(constant->filtersFootprint());
    EXPECT_TRUE(ScaleTexture<Color>(constant, image).filtersFootprint());
    EXPECT_FALSE(ScaleTexture<Color>(constant, constant).filtersFootprint());
    EXPECT_TRUE(CheckerboardTexture<Color>(constant, image, UvMapping{}).filtersFootprint());
    EXPECT_TRUE(AverageTexture(image).filtersFootprint());

    auto plain = std::make_shared<MatteMaterial>(constant, noSigma);
    auto textured = std::make_shared<MatteMaterial>(image, noSigma);
    EXPECT_FALSE(plain->filtersFootprint());
    EXPECT_TRUE(textured->filtersFootprint());
    EXPECT_TRUE(MixMaterial(plain, textured, constant).filtersFootprint());
    EXPECT_FALSE(MixMaterial(plain, plain, constant).filtersFootprint());
    EXPECT_TRUE(MixMaterial(plain, plain, image).filtersFootprint());
    Roughness rough{std::make_shared<AverageTexture>(image), noSigma};
    EXPECT_TRUE(PlasticMaterial(constant, constant, rough).filtersFootprint());
}

TEST(TextureChecker, AlternatesAndScales) {
    ParamSet ps;
    ps.add(numberParam("rgb", "tex1", {1, 0, 0}));
    ps.add(numberParam("rgb", "tex2", {0, 0, 1}));
    ps.add(numberParam("float", "uscale", {4}));
    ps.add(numberParam("float", "vscale", {4}));
    auto t = makeColorTexture("checkerboard", ps, {}, LoadContext{});
    EXPECT_EQ(t->eval(Vec2(0.1f, 0.1f)), Color(1, 0, 0));   // cell (0, 0)
    EXPECT_EQ(t->eval(Vec2(0.35f, 0.1f)), Color(0, 0, 1));  // cell (1, 0)
    EXPECT_EQ(t->eval(Vec2(0.35f, 0.35f)), Color(1, 0, 0)); // cell (1, 1)
    EXPECT_EQ(t->eval(Vec2(0.1f, 0.35f)), Color(0, 0, 1));  // cell (0, 1)
    EXPECT_EQ(t->eval(Vec2(-0.1f, 0.1f)), Color(0, 0, 1));  // cell (-1, 0)
}

TEST(TextureBasic, ConstantScaleAndNamedLookup) {
    NamedTextures named;
    ParamSet c;
    c.add(numberParam("rgb", "value", {0.2, 0.4, 0.6}));
    named.colors["c"] = makeColorTexture("constant", c, named, LoadContext{});
    ParamSet f;
    f.add(numberParam("float", "value", {0.5}));
    named.floats["f"] = makeFloatTexture("constant", f, named, LoadContext{});
    ParamSet s;
    s.add(stringParam("texture", "tex1", "c"));
    s.add(numberParam("rgb", "tex2", {2, 2, 2}));
    auto scaled = makeColorTexture("scale", s, named, LoadContext{});
    expectColor(scaled->eval(Vec2()), Color(0.4f, 0.8f, 1.2f));

    ParamSet m;
    m.add(stringParam("texture", "Kd", "c"));
    m.add(stringParam("texture", "Ks", "f"));  // a float texture where a colour is expected
    m.add(numberParam("rgb", "Kr", {0.1, 0.2, 0.3}));
    m.add(numberParam("float", "sigma", {10}));
    expectColor(getColorParam(m, "Kd", Color(), named)->eval(Vec2()), Color(0.2f, 0.4f, 0.6f));
    expectColor(getColorParam(m, "Ks", Color(), named)->eval(Vec2()), Color(0.5f));
    expectColor(getColorParam(m, "Kr", Color(), named)->eval(Vec2()), Color(0.1f, 0.2f, 0.3f));
    expectColor(getColorParam(m, "Kt", Color(0.7f), named)->eval(Vec2()), Color(0.7f));
    EXPECT_FLOAT_EQ(getFloatParam(m, "sigma", 0, named)->eval(Vec2()), 10);
    EXPECT_FLOAT_EQ(getFloatParam(m, "absent", 3, named)->eval(Vec2()), 3);
}

TEST(TextureBasic, UnknownTextureNameIsAnErrorAtTheParameter) {
    ParamSet m;
    Param p = stringParam("texture", "Kd", "nosuch");
    p.location = SourceLocation{"a.pbrt", 5, 9};
    m.add(p);
    try {
        getColorParam(m, "Kd", Color(), {});
        FAIL() << "no exception";
    } catch (const Error& e) {
        std::string msg = e.what();
        EXPECT_NE(msg.find("a.pbrt:5:9"), std::string::npos) << msg;
        EXPECT_NE(msg.find("nosuch"), std::string::npos) << msg;
    }
}

TEST(TextureBasic, UnknownClassWarnsAndGivesAConstant) {
    int before = warningCount();
    auto t = makeColorTexture("wrinkled", ParamSet{}, {}, LoadContext{});
    EXPECT_EQ(warningCount(), before + 1);
    EXPECT_EQ(t->eval(Vec2(0.2f, 0.2f)), Color(0.5f));
}

}  // namespace
}  // namespace viscache
