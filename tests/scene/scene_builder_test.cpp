// Building scenes from pbrt-v3 text: graphics state, transforms, camera, materials, area
// lights, shapes and their validation, and the shared production scenes.
#include <gmock/gmock.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "support/scenes.h"
#include "support/temp_files.h"
#include "viscache/scene/scene_builder.h"
#include "viscache/scene/scene_loader.h"
#include "viscache/util/error.h"
#include "viscache/util/log.h"

namespace viscache {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;

Scene load(const std::string& text, const std::string& dir = "", bool ignoreMissing = false) {
    LoadOptions o;
    o.ignoreMissing = ignoreMissing;
    return loadPbrtString(text, "t.pbrt", dir, o);
}

std::string errorOf(const std::string& text, const std::string& dir = "") {
    try {
        load(text, dir);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

void expectNear(Vec3 a, Vec3 b, float tol = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

const char* kTriangle =
    "Shape \"trianglemesh\" \"integer indices\" [0 1 2] \"point P\" [1 0 0  0 1 0  0 0 1]\n";

std::string world(const std::string& body) { return "WorldBegin\n" + body + "WorldEnd\n"; }

// ---- transforms --------------------------------------------------------------------------

TEST(SceneBuilder, TranslateThenScaleAppliesScaleFirst) {
    // CTM = T(1,0,0) * S(2): p -> 2p + (1,0,0).
    Scene s = load(world(std::string("Translate 1 0 0\nScale 2 2 2\n") + kTriangle));
    ASSERT_EQ(s.meshes.size(), 1u);
    const auto& p = s.meshes[0].positions;
    expectNear(p[0], {3, 0, 0});
    expectNear(p[1], {1, 2, 0});
    expectNear(p[2], {1, 0, 2});
}

TEST(SceneBuilder, Rotate90AboutZMovesXToY) {
    Scene s = load(world(
        "Rotate 90 0 0 1\n"
        "Shape \"trianglemesh\" \"integer indices\" [0 1 2] \"point P\" [1 0 0 0 1 0 0 0 1]\n"
        "  \"normal N\" [1 0 0 1 0 0 1 0 0]\n"));
    const TriangleMesh& m = s.meshes[0];
    expectNear(m.positions[0], {0, 1, 0});
    expectNear(m.positions[1], {-1, 0, 0});
    expectNear(m.positions[2], {0, 0, 1});
    expectNear(m.normals[0], {0, 1, 0});
}

TEST(SceneBuilder, NormalsUseTheInverseTransposeAndAreNormalised) {
    // Under Scale 2 1 1 a surface with normal (1,1,0) tilts towards y: the inverse transpose
    // gives (1/2, 1, 0), normalised.
    Scene s = load(world(
        "Scale 2 1 1\n"
        "Shape \"trianglemesh\" \"point P\" [0 0 0 1 -1 0 0 0 1] \"normal N\" [1 1 0 1 1 0 1 1 0]\n"));
    Vec3 expected = normalize(Vec3(0.5f, 1, 0));
    expectNear(s.meshes[0].normals[2], expected);
}

TEST(SceneBuilder, TransformIsColumnMajorAndReplacesTheCtm) {
    Scene s = load(world(
        "Translate 100 0 0\n"
        "Transform [1 0 0 0  0 1 0 0  0 0 1 0  5 6 7 1]\n"
        "ConcatTransform [2 0 0 0  0 2 0 0  0 0 2 0  0 0 0 1]\n" +
        std::string(kTriangle)));
    expectNear(s.meshes[0].positions[0], {7, 6, 7});
}

TEST(SceneBuilder, SingularTransformIsAnError) {
    EXPECT_THAT(errorOf(world("\n  Transform [0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0]\n")),
                HasSubstr("t.pbrt:3:3: Transform matrix is singular"));
}

TEST(SceneBuilder, LookAtThenCameraGivesCameraToWorld) {
    Scene s = load("LookAt 1 2 5  1 2 0  0 1 0\nCamera \"perspective\" \"float fov\" 30\n" +
                   world(kTriangle));
    const Transform& c2w = s.camera.cameraToWorld;
    expectNear(c2w.applyPoint({0, 0, 0}), {1, 2, 5});
    expectNear(c2w.applyVector({0, 0, 1}), {0, 0, -1});  // looks at the target
    expectNear(c2w.applyVector({0, 1, 0}), {0, 1, 0});
    // pbrt's camera space is left-handed: +x = up x forward.
    expectNear(c2w.applyVector({1, 0, 0}), cross(Vec3(0, 1, 0), Vec3(0, 0, -1)));
    EXPECT_FLOAT_EQ(s.camera.fovDegrees, 30.0f);
}

TEST(SceneBuilder, CameraDefaultsToPbrtsFov) {
    Scene s = load("Camera \"perspective\"\n" + world(kTriangle));
    EXPECT_FLOAT_EQ(s.camera.fovDegrees, 90.0f);
    EXPECT_TRUE(s.camera.cameraToWorld.isIdentity());
}

TEST(SceneBuilder, CoordSysTransformCameraPlacesShapesAtTheCamera) {
    Scene s = load("LookAt 0 0 5  0 0 0  0 1 0\nCamera \"perspective\"\n" +
                   world("CoordSysTransform \"camera\"\n"
                         "Shape \"trianglemesh\" \"point P\" [0 0 0 0 0 1 1 0 0]\n"));
    expectNear(s.meshes[0].positions[0], {0, 0, 5});
    expectNear(s.meshes[0].positions[1], {0, 0, 4});  // camera +z is world -z
}

TEST(SceneBuilder, NamedCoordinateSystemsRestoreTheirTransform) {
    Scene s = load(world("Translate 0 3 0\nCoordinateSystem \"lifted\"\nIdentity\n"
                         "Translate 100 0 0\nCoordSysTransform \"lifted\"\n" +
                         std::string(kTriangle)));
    expectNear(s.meshes[0].positions[0], {1, 3, 0});
}

TEST(SceneBuilder, UnknownCoordinateSystemWarns) {
    int before = warningCount();
    load(world("CoordSysTransform \"nowhere\"\n"));
    EXPECT_EQ(warningCount(), before + 1);
}

TEST(SceneBuilder, OtherCameraTypesWarnAndArePerspective) {
    int before = warningCount();
    Scene s = load("Camera \"orthographic\"\n" + world(""));
    EXPECT_EQ(warningCount(), before + 1);
    EXPECT_FLOAT_EQ(s.camera.fovDegrees, 90.0f);
}

TEST(SceneBuilder, BadFovIsAnErrorAtTheParameter) {
    EXPECT_THAT(errorOf("Camera \"perspective\" \"float fov\" [ 180 ]\n"),
                HasSubstr("t.pbrt:1:22: camera field of view must be in (0, 180)"));
    EXPECT_THAT(errorOf("Camera \"perspective\" \"float fov\" [ 10 20 ]\n"),
                HasSubstr("t.pbrt:1:22: parameter 'fov' expects 1 float value, got 2"));
}

// ---- options -----------------------------------------------------------------------------

TEST(SceneBuilder, RenderOptionsAreReadSilently) {
    int before = warningCount();
    Scene s = load(
        "Film \"image\" \"integer xresolution\" [ 320 ] \"integer yresolution\" [ 200 ]\n"
        "  \"string filename\" \"out.png\"\n"
        "Sampler \"halton\" \"integer pixelsamples\" 7\n"
        "PixelFilter \"gaussian\" \"float xwidth\" 2\n"
        "Integrator \"path\" \"integer maxdepth\" [ 3 ]\n"
        "Accelerator \"bvh\"\n" +
        world(""));
    EXPECT_EQ(s.width, 320);
    EXPECT_EQ(s.height, 200);
    EXPECT_EQ(s.pixelSamples, 7);
    EXPECT_EQ(s.maxDepth, 3);
    EXPECT_EQ(warningCount(), before);
}

TEST(SceneBuilder, BadOptionsAreErrors) {
    EXPECT_THAT(errorOf("Film \"image\" \"integer xresolution\" 0"), HasSubstr("t.pbrt:1:1: film resolution"));
    EXPECT_THAT(errorOf("Film \"image\" \"float xresolution\" 10"),
                HasSubstr("t.pbrt:1:14: parameter 'xresolution' has type 'float', expected 'integer'"));
    EXPECT_THAT(errorOf("Integrator \"path\" \"integer maxdepth\" -1"), HasSubstr("t.pbrt:1:19: maxdepth"));
    EXPECT_THAT(errorOf("WorldBegin\nCamera \"perspective\""),
                HasSubstr("t.pbrt:2:1: Camera must come before WorldBegin"));
    EXPECT_THAT(errorOf(kTriangle), HasSubstr("t.pbrt:1:1: Shape is only allowed between WorldBegin"));
}

// ---- attribute and transform blocks -------------------------------------------------------

TEST(SceneBuilder, AttributeBlocksRestoreTransformAndMaterial) {
    Scene s = load(world(
        "Material \"matte\"\n"
        "AttributeBegin\n  Translate 0 0 10\n  Material \"plastic\"\n  " + std::string(kTriangle) +
        "AttributeEnd\n" + kTriangle));
    ASSERT_EQ(s.meshes.size(), 2u);
    EXPECT_FLOAT_EQ(s.meshes[0].positions[0].z, 10.0f);
    EXPECT_FLOAT_EQ(s.meshes[1].positions[0].z, 0.0f);
    EXPECT_EQ(s.meshes[0].materialId, 1u);
    EXPECT_EQ(s.meshes[1].materialId, 0u);
}

TEST(SceneBuilder, TransformBlocksRestoreOnlyTheTransform) {
    Scene s = load(world("TransformBegin\n Translate 0 0 10\n Material \"matte\"\nTransformEnd\n" +
                         std::string(kTriangle)));
    EXPECT_FLOAT_EQ(s.meshes[0].positions[0].z, 0.0f);
    EXPECT_EQ(s.meshes[0].materialId, 0u);  // the Material inside still applies
    EXPECT_EQ(s.materials.size(), 1u);
}

TEST(SceneBuilder, UnbalancedEndsAreErrorsWithLocation) {
    EXPECT_THAT(errorOf(world("\n AttributeEnd\n")),
                HasSubstr("t.pbrt:3:2: AttributeEnd without a matching AttributeBegin"));
    EXPECT_THAT(errorOf(world("TransformEnd\n")),
                HasSubstr("t.pbrt:2:1: TransformEnd without a matching TransformBegin"));
    EXPECT_THAT(errorOf(world("AttributeBegin\nTransformEnd\n")),
                HasSubstr("t.pbrt:3:1: TransformEnd does not match the AttributeBegin at t.pbrt:2:1"));
}

// pbrt-v3 warned; pbrt-v4 refuses the scene ("Missing end to AttributeBegin"), as we do.
TEST(SceneBuilder, UnclosedBlocksAreErrorsAtWorldEndAndAtEndOfFile) {
    EXPECT_THAT(errorOf(world("AttributeBegin\nTransformBegin\n")),
                HasSubstr("t.pbrt:3:1: TransformBegin without a matching TransformEnd (2 blocks "
                          "are open at t.pbrt:4:1)"));
    EXPECT_THAT(errorOf("WorldBegin\nAttributeBegin\n" + std::string(kTriangle)),
                HasSubstr("t.pbrt:2:1: AttributeBegin without a matching AttributeEnd"));
    EXPECT_THAT(errorOf("WorldBegin\nObjectBegin \"o\"\n"),
                HasSubstr("ObjectBegin \"o\" without ObjectEnd"));
}

TEST(SceneBuilder, NoWorldBeginIsAnError) {
    EXPECT_THAT(errorOf("LookAt 0 0 1  0 0 0  0 1 0\n"),
                HasSubstr("t.pbrt:2:1: end of file before WorldBegin"));
}

TEST(SceneBuilder, BlockNestingDepthIsBounded) {
    std::string deep;
    for (int i = 0; i < kMaxBlockDepth; ++i)
        deep += i % 2 ? "AttributeBegin\n" : "TransformBegin\n";
    std::string closing;
    for (int i = kMaxBlockDepth; i-- > 0;) closing += i % 2 ? "AttributeEnd\n" : "TransformEnd\n";
    EXPECT_NO_THROW(load(world(deep + closing)));  // at the limit: fine
    EXPECT_THAT(errorOf(world(deep + "AttributeBegin\n")),
                HasSubstr(fmt::format("t.pbrt:{}:1: AttributeBegin nested deeper than {} blocks",
                                      kMaxBlockDepth + 2, kMaxBlockDepth)));
}

TEST(SceneBuilder, NumbersPastFloatRangeAreErrorsNamingTheParameter) {
    EXPECT_THAT(errorOf(world("Shape \"sphere\" \"float radius\" -3.5e38\n")),
                HasSubstr("t.pbrt:2:16: parameter 'radius': value -3.5e+38 is out of the range "
                          "of a float"));
}

TEST(SceneBuilder, ReverseOrientationAndMirroringFlipNormals) {
    Scene s = load(world(
        "AttributeBegin ReverseOrientation " + std::string(kTriangle) + "AttributeEnd\n"
        "AttributeBegin Scale -1 1 1 " + kTriangle + "AttributeEnd\n"
        "AttributeBegin ReverseOrientation Scale -1 1 1 " + kTriangle + "AttributeEnd\n" +
        kTriangle));
    ASSERT_EQ(s.meshes.size(), 4u);
    EXPECT_TRUE(s.meshes[0].flipNormals);
    EXPECT_TRUE(s.meshes[1].flipNormals);
    EXPECT_FALSE(s.meshes[2].flipNormals);
    EXPECT_FALSE(s.meshes[3].flipNormals);
}

// ---- materials and textures ----------------------------------------------------------------

TEST(SceneBuilder, OneMaterialEntryPerDirective) {
    Scene s = load(world(
        std::string(kTriangle) +  // before any material: the default material
        "MakeNamedMaterial \"red\" \"string type\" \"matte\" \"rgb Kd\" [0.8 0.1 0.1]\n"
        "MakeNamedMaterial \"glass\" \"string type\" \"glass\"\n"
        "NamedMaterial \"red\"\n" + kTriangle + kTriangle +
        "NamedMaterial \"glass\"\n" + kTriangle +
        "Material \"metal\"\n" + kTriangle +
        "NamedMaterial \"red\"\n" + kTriangle));
    ASSERT_EQ(s.meshes.size(), 6u);
    EXPECT_EQ(s.materials.size(), 4u);  // default, red, glass, metal
    uint32_t def = s.meshes[0].materialId;
    uint32_t red = s.meshes[1].materialId;
    EXPECT_EQ(s.meshes[2].materialId, red);
    EXPECT_EQ(s.meshes[5].materialId, red);
    EXPECT_NE(s.meshes[3].materialId, red);
    EXPECT_NE(s.meshes[3].materialId, def);
    EXPECT_NE(s.meshes[4].materialId, s.meshes[3].materialId);
    for (const TriangleMesh& m : s.meshes) EXPECT_LT(m.materialId, s.materials.size());
}

TEST(SceneBuilder, NamedMaterialsAreScopedByAttributes) {
    EXPECT_THAT(errorOf(world("AttributeBegin\nMakeNamedMaterial \"a\" \"string type\" \"matte\"\n"
                              "AttributeEnd\nNamedMaterial \"a\"\n")),
                HasSubstr("t.pbrt:5:1: unknown named material 'a'"));
}

TEST(SceneBuilder, MaterialErrors) {
    EXPECT_THAT(errorOf(world("NamedMaterial \"nope\"\n")), HasSubstr("t.pbrt:2:1: unknown named material 'nope'"));
    EXPECT_THAT(errorOf(world("MakeNamedMaterial \"x\" \"rgb Kd\" [1 1 1]\n")),
                HasSubstr("t.pbrt:2:1: MakeNamedMaterial \"x\" needs a \"string type\""));
    EXPECT_THAT(errorOf(world("Texture \"t\" \"vector\" \"constant\"\n")),
                HasSubstr("t.pbrt:2:1: unknown texture type 'vector'"));
}

TEST(SceneBuilder, TexturesOfBothKindsAreAccepted) {
    Scene s = load(world("Texture \"c\" \"spectrum\" \"constant\" \"rgb value\" [1 0 0]\n"
                         "Texture \"f\" \"float\" \"constant\" \"float value\" 0.5\n" +
                         std::string(kTriangle)));
    EXPECT_EQ(s.meshes.size(), 1u);
}

// ---- lights --------------------------------------------------------------------------------

TEST(SceneBuilder, AreaLightMarksShapesOfItsBlock) {
    Scene s = load(world(
        "AttributeBegin\n"
        "  AreaLightSource \"diffuse\" \"rgb L\" [1 2 3] \"rgb scale\" [2 2 2] \"bool twosided\" \"true\"\n"
        "  " + std::string(kTriangle) + "  " + kTriangle +
        "AttributeEnd\n"
        "AttributeBegin\n"
        "  AreaLightSource \"diffuse\" \"blackbody L\" [3000 1] \"float scale\" 4\n"
        "  ReverseOrientation " + kTriangle +
        "AttributeEnd\n" + kTriangle));
    ASSERT_EQ(s.meshes.size(), 4u);
    EXPECT_EQ(s.meshes[0].emission, Color(2, 4, 6));
    EXPECT_TRUE(s.meshes[0].twoSidedEmission);
    EXPECT_EQ(s.meshes[1].emission, Color(2, 4, 6));
    // A 3000 K blackbody normalised to a maximum of 1, times 4: warm, red strongest.
    EXPECT_NEAR(s.meshes[2].emission.r, 4.0f, 1e-4f);
    EXPECT_GT(s.meshes[2].emission.g, s.meshes[2].emission.b);
    EXPECT_LT(s.meshes[2].emission.b, 2.0f);
    EXPECT_FALSE(s.meshes[2].twoSidedEmission);
    EXPECT_TRUE(s.meshes[2].flipNormals);
    EXPECT_TRUE(s.meshes[3].emission.isBlack());
    EXPECT_EQ(s.meshes[3].lightId, kInvalidId);
    // Every light id points at a distinct light (lights the factory could not make are skipped).
    std::set<uint32_t> ids;
    for (const TriangleMesh& m : s.meshes)
        if (m.lightId != kInvalidId) {
            EXPECT_LT(m.lightId, s.lights.size());
            ids.insert(m.lightId);
        }
    EXPECT_LE(ids.size(), 3u);
}

TEST(SceneBuilder, UnsupportedAreaLightWarns) {
    int before = warningCount();
    Scene s = load(world("AreaLightSource \"projector\"\n" + std::string(kTriangle)));
    EXPECT_EQ(warningCount(), before + 1);
    EXPECT_TRUE(s.meshes[0].emission.isBlack());
}

TEST(SceneBuilder, LightSourceMustBeInTheWorld) {
    EXPECT_THAT(errorOf("LightSource \"point\""), HasSubstr("t.pbrt:1:1: LightSource is only allowed"));
}

// ---- shapes --------------------------------------------------------------------------------

TEST(SceneBuilder, TriangleMeshUvVariantsAndSingleTriangleWithoutIndices) {
    Scene s = load(world(
        "Shape \"trianglemesh\" \"point P\" [0 0 0 1 0 0 0 1 0] \"float st\" [0 0 1 0 0 1]\n"
        "Shape \"trianglemesh\" \"point P\" [0 0 0 1 0 0 0 1 0] \"point2 uv\" [0 0 .5 0 0 .5]\n"));
    ASSERT_EQ(s.meshes.size(), 2u);
    EXPECT_EQ(s.meshes[0].indices, (std::vector<uint32_t>{0, 1, 2}));
    ASSERT_EQ(s.meshes[0].uvs.size(), 3u);
    EXPECT_FLOAT_EQ(s.meshes[0].uvs[1].x, 1.0f);
    EXPECT_FLOAT_EQ(s.meshes[1].uvs[1].x, 0.5f);
    EXPECT_EQ(s.meshes[0].name, "t.pbrt:2");
}

TEST(SceneBuilder, MalformedTriangleMeshesAreErrorsAtTheParameter) {
    struct Case { std::string shape; std::string what; };
    const Case cases[] = {
        {"\"integer indices\" [0 1 2 0] \"point P\" [0 0 0 1 0 0 0 1 0]",
         "t.pbrt:2:22: trianglemesh 'indices' holds 4 values, not a multiple of 3"},
        {"\"integer indices\" [0 1 3] \"point P\" [0 0 0 1 0 0 0 1 0]",
         "t.pbrt:2:22: trianglemesh index 3 out of range (3 vertices in P)"},
        {"\"integer indices\" [0 1 2] \"point P\" []", "t.pbrt:2:48: trianglemesh needs a non-empty"},
        {"\"integer indices\" [0 1 2]", "t.pbrt:2:1: trianglemesh needs a non-empty \"point P\""},
        {"\"point P\" [0 0 0 1 0 0 0 1 0 1 1 1]", "needs \"integer indices\""},
        {"\"integer indices\" [0 1 2] \"point P\" [0 0 0 1 0 0 0 1 0] \"normal N\" [0 0 1]",
         "t.pbrt:2:78: trianglemesh has 1 normals in N but 3 points in P"},
        {"\"integer indices\" [0 1 2] \"point P\" [0 0 0 1 0 0 0 1 0] \"float uv\" [0 0 1 0]",
         "t.pbrt:2:78: trianglemesh has 4 values in 'uv' but needs 2 per point"},
        {"\"integer indices\" [0 1 2] \"point P\" [0 0 0 1 0 0 0 1]",
         "t.pbrt:2:48: parameter 'P' expects a multiple of 3 numbers"},
        {"\"integer indices\" [0 1.5 2] \"point P\" [0 0 0 1 0 0 0 1 0]",
         "t.pbrt:2:22: parameter 'indices' expects integer values, got 1.5"},
    };
    for (const Case& c : cases)
        EXPECT_THAT(errorOf(world("Shape \"trianglemesh\" " + c.shape + "\n")), HasSubstr(c.what))
            << c.shape;
}

TEST(SceneBuilder, SphereIsTessellatedOutwardWithAnalyticNormals) {
    Scene s = load(world("Translate 1 2 3\nShape \"sphere\" \"float radius\" 2\n"));
    ASSERT_EQ(s.meshes.size(), 1u);
    const TriangleMesh& m = s.meshes[0];
    Vec3 c(1, 2, 3);
    EXPECT_GT(m.triangleCount(), 2000u);  // fine enough to look round
    for (size_t i = 0; i < m.positions.size(); ++i) {
        EXPECT_NEAR(distance(m.positions[i], c), 2.0f, 1e-4f);
        expectNear(m.normals[i], (m.positions[i] - c) / 2.0f, 1e-4f);
        EXPECT_GE(m.uvs[i].x, 0.0f);
        EXPECT_LE(m.uvs[i].y, 1.0f);
    }
    double area = 0;
    for (size_t t = 0; t < m.triangleCount(); ++t) {
        Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
             d = m.positions[m.indices[3 * t + 2]];
        Vec3 n = cross(b - a, d - a);
        ASSERT_GT(length(n), 0.0f) << "degenerate triangle " << t;
        EXPECT_GT(dot(n, (a + b + d) / 3.0f - c), 0.0f) << "triangle " << t << " faces inward";
        area += 0.5 * length(n);
    }
    EXPECT_NEAR(area, 4 * kPi * 4, 0.01 * 4 * kPi * 4);  // within 1% of 4 pi r^2
}

TEST(SceneBuilder, UnsupportedShapesAndUnknownParametersWarn) {
    int before = warningCount();
    testing::internal::CaptureStderr();
    Scene s = load(world("Shape \"disk\" \"float radius\" 1\n"
                         "Shape \"sphere\" \"float radius\" 1 \"float bogus\" 3\n"));
    std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(warningCount(), before + 2);
    EXPECT_EQ(s.meshes.size(), 1u);
    EXPECT_THAT(err, HasSubstr("t.pbrt:2:1: shape 'disk' is not supported"));
    EXPECT_THAT(err, HasSubstr("t.pbrt:3:33: unknown parameter 'bogus' for Shape \"sphere\""));
}

TEST(SceneBuilder, ObjectInstancesAreFlattenedWithTheirTransform) {
    Scene s = load(world("ObjectBegin \"tri\"\n  Translate 0 0 1\n  " + std::string(kTriangle) +
                         "ObjectEnd\n"
                         "Translate 10 0 0\nObjectInstance \"tri\"\n"
                         "Translate 10 0 0\nObjectInstance \"tri\"\n"));
    ASSERT_EQ(s.meshes.size(), 2u);
    expectNear(s.meshes[0].positions[0], {11, 0, 1});
    expectNear(s.meshes[1].positions[0], {21, 0, 1});
    EXPECT_THAT(errorOf(world("ObjectInstance \"none\"\n")), HasSubstr("t.pbrt:2:1: unknown object 'none'"));
}

// ---- plymesh and files ----------------------------------------------------------------------

const char* kPlyQuad =
    "ply\nformat ascii 1.0\nelement vertex 4\n"
    "property float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";

TEST(SceneBuilder, PlyMeshIsRelativeToTheSceneAndTransformed) {
    fs::path dir = test::freshTempDir("builder_ply");
    test::writeTextFile(dir / "models" / "quad.ply", kPlyQuad);
    Scene s = load(world("Translate 0 0 -2\nShape \"plymesh\" \"string filename\" \"models/quad.ply\"\n"),
                   dir.string());
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.meshes[0].triangleCount(), 2u);
    expectNear(s.meshes[0].positions[2], {1, 1, -2});
    EXPECT_EQ(s.meshes[0].name, "models/quad.ply");
}

TEST(SceneBuilder, BrokenPlyIsAnErrorNamingDirectiveAndFile) {
    fs::path dir = test::freshTempDir("builder_broken_ply");
    std::string broken(kPlyQuad);
    test::writeTextFile(dir / "b.ply", broken.substr(0, broken.size() - 5));
    EXPECT_THAT(errorOf(world("Shape \"plymesh\" \"string filename\" \"b.ply\"\n"), dir.string()),
                testing::AllOf(HasSubstr("t.pbrt:2:1"), HasSubstr("b.ply"), HasSubstr("element 'face'")));
}

TEST(SceneBuilder, MissingPlyIsAnErrorUnlessIgnored) {
    std::string text = world(std::string(kTriangle) +
                             "AttributeBegin\n  Shape \"plymesh\" \"string filename\" \"models/gone.ply\"\nAttributeEnd\n");
    std::string dir = test::freshTempDir("builder_missing_ply").string();
    try {
        load(text, dir);
        FAIL() << "missing plymesh accepted";
    } catch (const MissingFileError& e) {
        EXPECT_EQ(e.path(), "models/gone.ply");
        EXPECT_THAT(e.what(), HasSubstr("t.pbrt:4:3"));
        EXPECT_THAT(e.what(), HasSubstr("models/gone.ply"));
    }
    int before = warningCount();
    testing::internal::CaptureStderr();
    Scene s = load(text, dir, /*ignoreMissing=*/true);
    std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(warningCount(), before + 1);
    EXPECT_THAT(err, HasSubstr("models/gone.ply"));
    EXPECT_EQ(s.meshes.size(), 1u);
}

TEST(SceneBuilder, LoadSceneFollowsIncludesAndTheirDirectories) {
    fs::path dir = test::freshTempDir("builder_include");
    test::writeTextFile(dir / "scene.pbrt",
              "Film \"image\" \"integer xresolution\" 64 \"integer yresolution\" 32\n"
              "WorldBegin\nInclude \"geometry/part.pbrt\"\nWorldEnd\n");
    test::writeTextFile(dir / "geometry" / "part.pbrt", "Shape \"plymesh\" \"string filename\" \"quad.ply\"\n");
    test::writeTextFile(dir / "geometry" / "quad.ply", kPlyQuad);
    Scene s = loadScene((dir / "scene.pbrt").string());
    EXPECT_EQ(s.width, 64);
    EXPECT_EQ(s.triangleCount(), 2u);
    EXPECT_EQ(s.source, (dir / "scene.pbrt").string());
}

TEST(SceneBuilder, LoadSceneOfMissingFileIsMissingFileError) {
    EXPECT_THROW(loadScene((test::freshTempDir("builder_nofile") / "scene.pbrt").string()), MissingFileError);
}

TEST(SceneBuilder, BareMeshFilesGetCameraMaterialAndFraming) {
    fs::path dir = test::freshTempDir("builder_bare");
    test::writeTextFile(dir / "quad.ply", kPlyQuad);
    Scene s = loadScene((dir / "quad.ply").string());
    ASSERT_EQ(s.triangleCount(), 2u);
    EXPECT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.meshes[0].materialId, 0u);
    EXPECT_FLOAT_EQ(s.camera.fovDegrees, 40.0f);
    // The camera looks at the box centre from outside its bounding sphere.
    Vec3 eye = s.camera.cameraToWorld.applyPoint({0, 0, 0});
    Vec3 fwd = s.camera.cameraToWorld.applyVector({0, 0, 1});
    Vec3 centre(0.5f, 0.5f, 0);
    expectNear(normalize(fwd), normalize(centre - eye), 1e-4f);
    float r = 0.5f * std::sqrt(2.0f);
    EXPECT_GE(distance(eye, centre) * std::sin(20.0f * kPi / 180.0f), r);
    EXPECT_GT(eye.y, centre.y);  // from above
}

// ---- the shared production scenes -----------------------------------------------------------

TEST(SceneBuilder, CornellBox) {
    VISCACHE_REQUIRE_SCENE(path, "cornell-box");
    Scene s = loadScene(path);
    // Five walls and the light are quads (2 triangles each), the two boxes have 6 quads each.
    EXPECT_EQ(s.triangleCount(), 6u * 2 + 2u * 12);
    EXPECT_EQ(s.meshes.size(), 8u);
    EXPECT_EQ(s.width, 1024);
    EXPECT_EQ(s.height, 1024);
    EXPECT_EQ(s.maxDepth, 65);
    EXPECT_EQ(s.pixelSamples, 64);
    EXPECT_FLOAT_EQ(s.camera.fovDegrees, 19.5f);
    EXPECT_EQ(s.materials.size(), 8u);  // eight MakeNamedMaterial, no default needed
    // World-to-camera is (x, y - 1, 6.8 - z): the camera sits at (0, 1, 6.8) looking down -z.
    expectNear(s.camera.cameraToWorld.applyPoint({0, 0, 0}), {0, 1, 6.8f}, 1e-5f);
    expectNear(s.camera.cameraToWorld.applyVector({0, 0, 1}), {0, 0, -1});
    int emissive = 0;
    for (const TriangleMesh& m : s.meshes)
        if (!m.emission.isBlack()) {
            ++emissive;
            EXPECT_EQ(m.emission, Color(17, 12, 4));
            EXPECT_NEAR(m.positions[0].y, 1.98f, 1e-5f);
        }
    EXPECT_EQ(emissive, 1);
}

TEST(SceneBuilder, BedroomNamesEveryMissingFileInOneError) {
    VISCACHE_REQUIRE_SCENE(path, "bedroom");
    // README: exactly these files are absent from the shared bedroom. All of them are named
    // in one error, each with the line that references it, as written in the scene.
    try {
        loadScene(path);
        FAIL() << "bedroom loaded although files are missing";
    } catch (const MissingFileError& e) {
        EXPECT_EQ(e.path(), "textures/wood4.tga");  // the first, in file order
        EXPECT_THAT(e.what(), HasSubstr("3 referenced files not found"));
        EXPECT_THAT(e.what(), HasSubstr("scene.pbrt:118:3: models/Mesh019.ply"));
        EXPECT_THAT(e.what(), HasSubstr("scene.pbrt:10:2: textures/wood4.tga"));
        EXPECT_THAT(e.what(), HasSubstr("scene.pbrt:11:2: textures/panel-wood-3.tga"));
        EXPECT_THAT(e.what(), HasSubstr("--ignore-missing"));
    }
}

TEST(SceneBuilder, IgnoreMissingWarnsOncePerAbsentFile) {
    VISCACHE_REQUIRE_SCENE(path, "bedroom");
    LoadOptions options;
    options.ignoreMissing = true;
    int before = warningCount();
    Scene s = loadScene(path, options);
    EXPECT_EQ(warningCount() - before, 3);
    EXPECT_GT(s.triangleCount(), 400000u);
}

TEST(SceneBuilder, BedroomMissingMeshIsNamed) {
    VISCACHE_REQUIRE_SCENE(path, "bedroom");
    // With the (also absent) wood textures replaced by constants, the missing carpet mesh is
    // the only absent file, and the error must name it as the file writes it.
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = std::regex_replace(ss.str(), std::regex("\"texture Kd\" \\[ \"Texture0[34]\" \\]"),
                                          "\"rgb Kd\" [ 0.5 0.5 0.5 ]");
    text = std::regex_replace(text, std::regex("\n[^\n]*Texture \"Texture0[34]\"[^\n]*"), "\n");
    std::string dir = fs::path(path).parent_path().string();
    try {
        loadPbrtString(text, "bedroom.pbrt", dir);
        FAIL() << "bedroom loaded although models/Mesh019.ply is missing";
    } catch (const MissingFileError& e) {
        EXPECT_EQ(e.path(), "models/Mesh019.ply");
        EXPECT_THAT(e.what(), HasSubstr("bedroom.pbrt:118:3: referenced file not found: models/Mesh019.ply"));
    }
}

TEST(SceneBuilder, BedroomLoadsWithIgnoreMissing) {
    VISCACHE_REQUIRE_SCENE(path, "bedroom");
    int before = warningCount();
    LoadOptions o;
    o.ignoreMissing = true;
    Scene s = loadScene(path, o);
    EXPECT_GT(warningCount(), before);  // at least the skipped carpet mesh
    // README: about 450k triangles, one carpet half absent.
    EXPECT_GT(s.triangleCount(), 300000u);
    EXPECT_LT(s.triangleCount(), 600000u);
    EXPECT_EQ(s.width, 1280);
    EXPECT_EQ(s.height, 720);
    for (const TriangleMesh& m : s.meshes) {
        EXPECT_NE(m.name, "models/Mesh019.ply");
        EXPECT_LT(m.materialId, s.materials.size());
        if (!m.normals.empty()) {
            EXPECT_EQ(m.normals.size(), m.positions.size());
        }
    }
    int emissive = 0;
    for (const TriangleMesh& m : s.meshes) emissive += !m.emission.isBlack();
    EXPECT_EQ(emissive, 2);  // two area lights behind the windows
}

}  // namespace
}  // namespace viscache
