// The table of bad inputs (docs/bad_input.md): each row writes its files to a fresh
// directory, runs the real `viscache` program on them and checks the exit status, that
// nothing crashed or hung, and that stderr names the file and line at fault. Rows that
// pbrt-v4 would accept with a warning exit 0 and must print that warning.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "support/process.h"
#include "support/temp_files.h"
#include "viscache/util/memory.h"

namespace viscache::test {
namespace {

namespace fs = std::filesystem;

struct File {
    std::string path;  ///< relative to the row's directory
    std::string text;
    bool directory = false;  ///< make a directory of this name instead
};

struct Case {
    std::string name;
    std::vector<File> files;
    std::vector<std::string> args;  ///< "{dir}" stands for the row's directory
    int status;                     ///< expected exit status
    std::vector<std::string> stderrHas;
    /// Writes files that text cannot describe (binary, generated, copies of a real cache).
    std::function<void(const fs::path& dir)> prepare = nullptr;
};

// Every scene below starts with these four lines, so its own lines are numbered from 5.
const std::string kHead =
    "LookAt 0 0 5  0 0 0  0 1 0\n"
    "Camera \"perspective\" \"float fov\" 45\n"
    "WorldBegin\n"
    "LightSource \"point\" \"rgb I\" [10 10 10]\n";

std::string scene(const std::string& body) { return kHead + body; }

File pbrt(const std::string& body) { return {"bad.pbrt", scene(body)}; }

/// `viscache render FILE` at 8x8 pixels, 1 spp; `extra` holds flags and "--option value"
/// pairs, replacing the value of an option the defaults already give.
std::vector<std::string> render(std::vector<std::string> extra = {},
                                const std::string& file = "{dir}/bad.pbrt") {
    std::vector<std::string> a = {"render",  file,        "--spp", "1",     "--res",        "8x8",
                                  "--quiet", "--threads", "1",     "--out", "{dir}/out.exr"};
    for (size_t i = 0; i < extra.size(); ++i) {
        auto at = extra[i].rfind("--", 0) == 0 ? std::find(a.begin(), a.end(), extra[i]) : a.end();
        if (at != a.end() && i + 1 < extra.size() && at + 1 != a.end()) {
            *(at + 1) = extra[++i];
        } else {
            a.push_back(extra[i]);
        }
    }
    return a;
}

const std::string kPlyHead =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
const std::string kPlyVertices = "-1 -1 0\n1 -1 0\n0 1 0\n";
const std::string kPlyShape = "Shape \"plymesh\" \"string filename\" \"mesh.ply\"\n";

// A valid scene and a cache file built for it by the real program, for the rows that damage it.
const std::string kGoodScene = scene("Shape \"sphere\" \"float radius\" 1\n");

fs::path buildCache(const fs::path& dir, bool forThisScene) {
    fs::path cache = dir / (forThisScene ? "good.vcache" : "other.vcache");
    std::vector<std::string> argv = {viscacheBinary(), "cache", "build"};
    if (forThisScene) argv.push_back((dir / "bad.pbrt").string());
    for (const char* a : {"--records", "20", "--map-res", "8", "--steps", "0", "--quiet",
                          "--threads", "1", "--out"})
        argv.push_back(a);
    argv.push_back(cache.string());
    ProcessResult r = runProcess(argv, dir / "build.stderr");
    if (r.exitCode != 0) throw std::runtime_error("cache build failed: " + r.stderrText);
    return cache;
}

/// Copies of a good cache with `damage` applied to its bytes, written as bad.vcache.
std::function<void(const fs::path&)> damagedCache(std::function<void(std::string& bytes)> damage) {
    return [damage](const fs::path& dir) {
        fs::path good = buildCache(dir, true);
        std::ifstream in(good, std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        damage(bytes);
        std::ofstream(dir / "bad.vcache", std::ios::binary) << bytes;
    };
}

/// GoogleTest prints a row by its name (CTest lists it so), not as the bytes of the struct.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::vector<std::string> cacheRender() {
    return render({"--integrator", "cache-path", "--cache", "{dir}/bad.vcache"});
}

std::vector<Case> cases() {
    std::vector<Case> t;
    // ---- tokens ----------------------------------------------------------------------
    t.push_back({"UnterminatedString",
                 {pbrt("Material \"matte\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:10: unterminated string"}});
    t.push_back({"UnterminatedBracket",
                 {pbrt("Shape \"sphere\" \"float radius\" [ 1\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:31:", "'[' is never closed"}});
    t.push_back({"StrayClosingBracket",
                 {pbrt("]\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:1: expected a directive, got ']'"}});
    t.push_back({"UnknownEscape",
                 {pbrt("Material \"ma\\qtte\"\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:13: unknown escape sequence"}});
    t.push_back({"GarbageNumber",
                 {pbrt("Translate 1 2 3x\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:15: invalid number '3x'"}});
    t.push_back({"NumberOverflowsDouble",
                 {pbrt("Translate 1e999 0 0\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:11: invalid number '1e999'"}});
    t.push_back({"NaNLiteral",
                 {pbrt("Scale -nan 1 1\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:7: invalid number '-nan'"}});
    t.push_back({"InfinityWord",
                 {pbrt("Scale inf 1 1\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:7: expected 3 numbers for Scale, got 'inf'"}});
    t.push_back({"FloatParameterOverflowsFloat",
                 {pbrt("Shape \"sphere\" \"float radius\" 1e39\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:16:", "'radius'", "out of the range of a float"}});
    t.push_back({"PointOverflowsFloat",
                 {pbrt("Shape \"trianglemesh\" \"point P\" [0 0 0 1 0 0 0 1e40 0]\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:22:", "'P'", "out of the range of a float"}});
    // ---- parameters ------------------------------------------------------------------
    t.push_back({"StringForAFloat",
                 {pbrt("Shape \"sphere\" \"float radius\" \"big\"\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:31:", "expects numbers, got \"big\""}});
    t.push_back({"WrongDeclaredType",
                 {pbrt("Shape \"sphere\" \"string radius\" \"1\"\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:16:", "has type 'string', expected 'float'"}});
    t.push_back({"TooManyValues",
                 {pbrt("Shape \"sphere\" \"float radius\" [1 2]\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:16:", "expects 1 float value, got 2"}});
    t.push_back({"UnknownParameterType",
                 {pbrt("Shape \"sphere\" \"floot radius\" 1\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:16:", "unknown parameter type 'floot'"}});
    t.push_back({"DeclarationWithoutName",
                 {pbrt("Shape \"sphere\" \"float\" 1\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:16:", "expected parameter declaration"}});
    t.push_back({"NotABool",
                 {pbrt("AreaLightSource \"diffuse\" \"bool twosided\" \"maybe\"\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:43:", "\"true\" or \"false\""}});
    t.push_back({"NonIntegralInteger",
                 {{"bad.pbrt", "Film \"image\" \"integer xresolution\" 8.5\n" + kHead}},
                 render(),
                 1,
                 {"bad.pbrt:1:14:", "expects integer values, got 8.5"}});
    t.push_back({"MissingDirectiveArgument",
                 {pbrt("Translate 1 2 \"x\"\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:15: expected 3 numbers for Translate, got \"x\""}});
    t.push_back({"UnknownDirective",
                 {pbrt("Shpe \"sphere\"\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:1: unknown directive 'Shpe'"}});
    t.push_back({"UnknownParameterWarns",
                 {pbrt("Shape \"sphere\" \"float radius\" 1 \"float radiu\" 2\n")},
                 render(),
                 0,
                 {"warning: ", "bad.pbrt:5:33: unknown parameter 'radiu'"}});
    t.push_back({"UnsupportedShapeWarns",
                 {pbrt("Shape \"hyperboloid\"\n")},
                 render(),
                 0,
                 {"warning: ", "bad.pbrt:5:1: shape 'hyperboloid' is not supported"}});
    // ---- blocks ----------------------------------------------------------------------
    t.push_back({"UnmatchedAttributeEnd",
                 {pbrt("AttributeEnd\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:1: AttributeEnd without a matching AttributeBegin"}});
    t.push_back(
        {"MismatchedBlockEnd",
         {pbrt("AttributeBegin\nTransformEnd\n")},
         render(),
         1,
         {"bad.pbrt:6:1: TransformEnd does not match the AttributeBegin at ", "bad.pbrt:5:1"}});
    t.push_back({"UnclosedAttributeBegin",
                 {pbrt("AttributeBegin\nShape \"sphere\"\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:1: AttributeBegin without a matching AttributeEnd"}});
    {
        std::string deep;
        for (int i = 0; i < 5000; ++i) deep += "AttributeBegin\n";
        // Line 5 holds the first; the one past the limit of 4096 open blocks is on 4101.
        t.push_back({"NestingTooDeep",
                     {pbrt(deep)},
                     render(),
                     1,
                     {"bad.pbrt:4101:1:", "nested deeper than 4096"}});
    }
    t.push_back({"ShapeBeforeWorldBegin",
                 {{"bad.pbrt", "Shape \"sphere\"\n" + kHead}},
                 render(),
                 1,
                 {"bad.pbrt:1:1: Shape is only allowed between WorldBegin and WorldEnd"}});
    t.push_back({"CameraInsideWorld",
                 {pbrt("Camera \"perspective\"\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:1: Camera must come before WorldBegin"}});
    t.push_back({"UnknownPixelFilter",
                 {{"bad.pbrt", "PixelFilter \"blackman\"\n" + kHead}},
                 render(),
                 1,
                 {"bad.pbrt:1:1: unknown PixelFilter \"blackman\""}});
    t.push_back({"NegativeFilterWidth",
                 {{"bad.pbrt", "PixelFilter \"gaussian\" \"float xwidth\" -1\n" + kHead}},
                 render(),
                 1,
                 {"bad.pbrt:1:1: gaussian filter: its xwidth must be positive"}});
    t.push_back({"UnknownSampler",
                 {{"bad.pbrt", "Sampler \"metropolis\"\n" + kHead}},
                 render(),
                 1,
                 {"bad.pbrt:1:1: unknown sampler \"metropolis\"", "zsobol"}});
    t.push_back({"StratifiedStrataOutOfRange",
                 {{"bad.pbrt", "Sampler \"stratified\" \"integer xsamples\" 0\n" + kHead}},
                 render(),
                 1,
                 {"bad.pbrt:1:", "xsamples must be between 1 and 4096, got 0"}});
    t.push_back({"NoWorldBegin",
                 {{"bad.pbrt", "LookAt 0 0 5  0 0 0  0 1 0\n"}},
                 render(),
                 1,
                 {"bad.pbrt:2:1:", "end of file before WorldBegin"}});
    {
        // Each texture scales the one before by itself: lookups double per line, 2^41 for
        // the last, a hang on every shading point. Line 17's (8191 lookups) is refused.
        std::string body = "Texture \"t0\" \"spectrum\" \"constant\"\n";
        for (int i = 1; i <= 40; ++i)
            body += fmt::format(
                "Texture \"t{}\" \"spectrum\" \"scale\" \"texture tex1\" \"t{}\" "
                "\"texture tex2\" \"t{}\"\n",
                i, i - 1, i - 1);
        t.push_back({"TextureNestingExplodes",
                     {pbrt(body)},
                     render(),
                     1,
                     {"bad.pbrt:17:1:", "nested too far", "more than 4096 textures"}});
        std::string mixes = "MakeNamedMaterial \"m0\" \"string type\" \"matte\"\n";
        for (int i = 1; i <= 40; ++i)
            mixes += fmt::format(
                "MakeNamedMaterial \"m{}\" \"string type\" \"mix\" "
                "\"string namedmaterial1\" \"m{}\" \"string namedmaterial2\" "
                "\"m{}\"\n",
                i, i - 1, i - 1);
        t.push_back({"MixMaterialNestingExplodes",
                     {pbrt(mixes)},
                     render(),
                     1,
                     {"bad.pbrt:15:1:", "nested too far", "more than 1024 materials"}});
    }
    // ---- Include ---------------------------------------------------------------------
    t.push_back({"RecursiveInclude",
                 {pbrt("Include \"a.pbrt\"\n"), {"a.pbrt", "\n\nInclude \"bad.pbrt\"\n"}},
                 render(),
                 1,
                 {"a.pbrt:3:1: recursive Include of 'bad.pbrt'"}});
    {
        // bad.pbrt and inc0 to inc30 are 32 open files: inc30's Include is one too many.
        Case c{"IncludeTooDeep",
               {pbrt("Include \"inc0.pbrt\"\n")},
               render(),
               1,
               {"inc30.pbrt:1:1:", "Include nested deeper than 32 files"}};
        for (int i = 0; i < 40; ++i)
            c.files.push_back({"inc" + std::to_string(i) + ".pbrt",
                               "Include \"inc" + std::to_string(i + 1) + ".pbrt\"\n"});
        t.push_back(c);
    }
    t.push_back({"IncludeMissing",
                 {pbrt("Include \"nothere.pbrt\"\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:1: referenced file not found: nothere.pbrt"}});
    t.push_back({"IncludeDirectory",
                 {pbrt("Include \"sub\"\n"), {"sub", "", true}},
                 render(),
                 1,
                 {"bad.pbrt:5:1:", "sub", "is a directory"}});
    t.push_back({"SceneIsDirectory",
                 {{"dir.pbrt", "", true}},
                 render({}, "{dir}/dir.pbrt"),
                 1,
                 {"dir.pbrt", "is a directory"}});
    t.push_back(
        {"SceneMissing", {}, render({}, "{dir}/nothere.pbrt"), 1, {"nothere.pbrt", "not found"}});
    // ---- values ----------------------------------------------------------------------
    t.push_back({"FieldOfViewZero",
                 {{"bad.pbrt", "Camera \"perspective\" \"float fov\" 0\nWorldBegin\n"}},
                 render(),
                 1,
                 {"bad.pbrt:1:22:", "field of view must be in (0, 180)"}});
    t.push_back({"FilmResolutionZero",
                 {{"bad.pbrt", "Film \"image\" \"integer xresolution\" 0\n" + kHead}},
                 render(),
                 1,
                 {"bad.pbrt:1:1: film resolution must be positive, got 0x720"}});
    t.push_back({"FilmResolutionNegative",
                 {{"bad.pbrt", "Film \"image\" \"integer yresolution\" -4\n" + kHead}},
                 render(),
                 1,
                 {"bad.pbrt:1:1: film resolution must be positive, got 1280x-4"}});
    t.push_back({"FilmTooLargeToAllocate",
                 {{"bad.pbrt",
                   "Film \"image\" \"integer xresolution\" 2000000000 "
                   "\"integer yresolution\" 2000000000\n" +
                       kHead}},
                 {"render", "{dir}/bad.pbrt", "--spp", "1", "--quiet", "--out", "{dir}/out.exr"},
                 1,
                 {"bad.pbrt:1:1:", "2000000000x2000000000", "more than this machine's"}});
    t.push_back({"SphereRadiusZero",
                 {pbrt("Shape \"sphere\" \"float radius\" 0\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:1: sphere radius must be positive, got 0"}});
    t.push_back({"SphereRadiusNegative",
                 {pbrt("Shape \"sphere\" \"float radius\" -2\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:1: sphere radius must be positive, got -2"}});
    t.push_back({"LookAtDegenerate",
                 {{"bad.pbrt", "LookAt 1 1 1  1 1 1  0 1 0\nCamera \"perspective\"\nWorldBegin\n"}},
                 render(),
                 1,
                 {"bad.pbrt:1:1: LookAt eye and target are the same point"}});
    t.push_back({"SingularTransform",
                 {pbrt("ConcatTransform [0 0 0 0  0 0 0 0  0 0 0 0  0 0 0 1]\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:1: ConcatTransform matrix is singular"}});
    t.push_back({"ZeroScaleIsAccepted",
                 {pbrt("AttributeBegin\nAreaLightSource \"diffuse\"\nScale 0 0 0\n"
                       "Shape \"sphere\"\nAttributeEnd\nShape \"sphere\"\n")},
                 render(),
                 0,
                 {}});
    t.push_back({"NegativeRadiance",
                 {pbrt("AreaLightSource \"diffuse\" \"rgb L\" [-1 1 1]\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:1: area light radiance L must be finite and non-negative"}});
    t.push_back({"MeshIndexOutOfRange",
                 {pbrt("Shape \"trianglemesh\" \"point P\" [0 0 0 1 0 0 0 1 0] "
                       "\"integer indices\" [0 1 3]\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:52:", "index 3 out of range (3 vertices in P)"}});
    t.push_back({"MeshIndicesNotTriples",
                 {pbrt("Shape \"trianglemesh\" \"point P\" [0 0 0 1 0 0 0 1 0] "
                       "\"integer indices\" [0 1 2 0]\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:52:", "4 values, not a multiple of 3"}});
    t.push_back({"MeshPointsNotTriples",
                 {pbrt("Shape \"trianglemesh\" \"point P\" [0 0 0 1 0 0 0 1]\n")},
                 render(),
                 1,
                 {"bad.pbrt:5:22:", "multiple of 3"}});
    // ---- PLY files -------------------------------------------------------------------
    // The index 5 is on line 13 (9 header lines, 3 vertices), column 7.
    t.push_back({"PlyIndexOutOfRange",
                 {pbrt(kPlyShape), {"mesh.ply", kPlyHead + kPlyVertices + "3 0 1 5\n"}},
                 render(),
                 1,
                 {"bad.pbrt:5:1:", "mesh.ply:13:7:", "out of range"}});
    t.push_back({"PlyCountLargerThanData",
                 {pbrt(kPlyShape),
                  {"mesh.ply",
                   "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                   "property float y\nproperty float z\nelement face 1\n"
                   "property list uchar int vertex_indices\nend_header\n" +
                       kPlyVertices + "3 0 1 2\n"}},
                 render(),
                 1,
                 {"bad.pbrt:5:1:", "mesh.ply"}});
    t.push_back({"PlyUnsupportedPropertyType",
                 {pbrt(kPlyShape),
                  {"mesh.ply",
                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty int128 x\n"
                   "end_header\n"}},
                 render(),
                 1,
                 {"bad.pbrt:5:1:", "mesh.ply:4:", "int128"}});
    t.push_back({"PlyTruncatedBinary",
                 {pbrt(kPlyShape),
                  {"mesh.ply",
                   "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                   "property float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uchar int vertex_indices\n"
                   "end_header\n0123456789"}},
                 render(),
                 1,
                 {"bad.pbrt:5:1:", "mesh.ply", "truncated"}});
    t.push_back({"PlyNotAPly",
                 {pbrt(kPlyShape), {"mesh.ply", "hello, world\n"}},
                 render(),
                 1,
                 {"bad.pbrt:5:1:", "mesh.ply"}});
    t.push_back({"PlyIsDirectory",
                 {pbrt(kPlyShape), {"mesh.ply", "", true}},
                 render(),
                 1,
                 {"bad.pbrt:5:1:", "mesh.ply", "is a directory"}});
    t.push_back({"PlyMissing",
                 {pbrt(kPlyShape)},
                 render(),
                 1,
                 {"bad.pbrt:5:1: referenced file not found: mesh.ply", "--ignore-missing"}});
    t.push_back(
        {"PlyMissingIgnoredWarns",
         {pbrt(kPlyShape)},
         render({"--ignore-missing"}),
         0,
         {"warning: ", "bad.pbrt:5:1: referenced file not found: mesh.ply; the shape is skipped"}});
    // ---- textures --------------------------------------------------------------------
    const std::string texture =
        "Texture \"t\" \"spectrum\" \"imagemap\" \"string filename\" \"tex.png\"\n";
    t.push_back({"TextureNotAnImage",
                 {pbrt(texture), {"tex.png", "not an image\n"}},
                 render(),
                 1,
                 {"bad.pbrt:5:", "tex.png"}});
    t.push_back({"TextureIsDirectory",
                 {pbrt(texture), {"tex.png", "", true}},
                 render(),
                 1,
                 {"bad.pbrt:5:", "tex.png", "is a directory"}});
    t.push_back({"TextureMissingIgnoredWarns",
                 {pbrt(texture)},
                 render({"--ignore-missing"}),
                 0,
                 {"warning: ",
                  "bad.pbrt:5:1: referenced file not found: tex.png; the texture is a constant"}});
    // ---- cache files -----------------------------------------------------------------
    t.push_back({"CacheNotACache",
                 {{"bad.pbrt", kGoodScene}, {"bad.vcache", "hello\n"}},
                 cacheRender(),
                 1,
                 {"bad.vcache: not a viscache cache file"}});
    t.push_back({"CacheTruncated",
                 {{"bad.pbrt", kGoodScene}},
                 cacheRender(),
                 1,
                 {"bad.vcache: truncated cache file"},
                 damagedCache([](std::string& b) { b.resize(b.size() / 2); })});
    t.push_back({"CacheCorrupt",
                 {{"bad.pbrt", kGoodScene}},
                 cacheRender(),
                 1,
                 {"bad.vcache: corrupt cache file (checksum mismatch in record 1"},
                 damagedCache([](std::string& b) { b[72 + 70] ^= 0x10; })});
    t.push_back({"CacheWrongVersion",
                 {{"bad.pbrt", kGoodScene}},
                 cacheRender(),
                 1,
                 {"bad.vcache: cache file format version 99"},
                 damagedCache([](std::string& b) { b[8] = 99; })});
    t.push_back({"CacheForeignScene",
                 {{"bad.pbrt", kGoodScene}},
                 render({"--integrator", "cache-path", "--cache", "{dir}/other.vcache"}),
                 1,
                 {"other.vcache: was built for another scene"},
                 [](const fs::path& dir) { buildCache(dir, false); }});
    t.push_back({"CacheIsDirectory",
                 {{"bad.pbrt", kGoodScene}, {"bad.vcache", "", true}},
                 cacheRender(),
                 1,
                 {"bad.vcache: cannot open the cache file (Is a directory)"}});
    t.push_back({"CacheTooLargeForMemory",
                 {},
                 {"cache", "build", "--records", "10000000", "--map-res", "1024", "--quiet",
                  "--out", "{dir}/huge.vcache"},
                 1,
                 {"more than this machine's"}});
    // ---- command line ----------------------------------------------------------------
    t.push_back({"SppZero", {{"bad.pbrt", kGoodScene}}, render({"--spp", "0"}), 2, {"--spp"}});
    t.push_back(
        {"SppNotANumber", {{"bad.pbrt", kGoodScene}}, render({"--spp", "many"}), 2, {"--spp"}});
    t.push_back({"ResolutionMalformed",
                 {{"bad.pbrt", kGoodScene}},
                 render({"--res", "8by8"}),
                 2,
                 {"--res 8by8: expected WIDTHxHEIGHT"}});
    t.push_back({"ResolutionTooLarge",
                 {{"bad.pbrt", kGoodScene}},
                 render({"--res", "100000x8"}),
                 2,
                 {"--res 100000x8"}});
    t.push_back({"OutputExtension",
                 {{"bad.pbrt", kGoodScene}},
                 render({"--out", "{dir}/out.txt"}),
                 2,
                 {"out.txt: expected a file name ending"}});
    t.push_back({"NegativeThreads",
                 {{"bad.pbrt", kGoodScene}},
                 render({"--threads", "-1"}),
                 2,
                 {"--threads"}});
    t.push_back(
        {"UnknownOption", {{"bad.pbrt", kGoodScene}}, render({"--sppp", "4"}), 2, {"--sppp"}});
    t.push_back({"SubdivideTooFar",
                 {{"bad.pbrt", kGoodScene}},
                 render({"--subdivide", "12"}),
                 1,
                 {"--subdivide 12: "}});
    t.push_back({"UnknownFilterOption",
                 {{"bad.pbrt", kGoodScene}},
                 render({"--filter", "blackman"}),
                 2,
                 {"--filter", "blackman"}});
    t.push_back({"UnknownIntegrator",
                 {{"bad.pbrt", kGoodScene}},
                 render({"--integrator", "bdpt"}),
                 2,
                 {"--integrator bdpt: unknown integrator"}});
    t.push_back({"CompareUnknownMethod",
                 {{"bad.pbrt", kGoodScene}},
                 {"compare", "{dir}/bad.pbrt", "--time", "1", "--integrators", "path,bdpt",
                  "--quiet", "--out-dir", "{dir}/cmp", "--json", "{dir}/cmp.json"},
                 2,
                 {"--integrators: unknown method bdpt"}});
    t.push_back({"CompareSplitOfAnIrMethod",
                 {{"bad.pbrt", kGoodScene}},
                 {"compare", "{dir}/bad.pbrt", "--time", "1", "--integrators",
                  "path,cache-path-b1@2,ir:exact@auto", "--quiet", "--out-dir", "{dir}/cmp",
                  "--json", "{dir}/cmp.json"},
                 2,
                 {"ir:exact@auto", "@auto or @1 to @64"}});
    t.push_back({"CompareMethodSettingMalformed",
                 {{"bad.pbrt", kGoodScene}},
                 {"compare", "{dir}/bad.pbrt", "--time", "1", "--integrators",
                  "path,cache-path-b1@gap=wide", "--quiet", "--out-dir", "{dir}/cmp", "--json",
                  "{dir}/cmp.json"},
                 2,
                 {"cache-path-b1@gap=wide", "expected @gap=F"}});
    t.push_back({"CompareCacheSettingOfPath",
                 {{"bad.pbrt", kGoodScene}},
                 {"compare", "{dir}/bad.pbrt", "--time", "1", "--integrators", "path@checked=2",
                  "--quiet", "--out-dir", "{dir}/cmp", "--json", "{dir}/cmp.json"},
                 2,
                 {"path@checked=2", "a cache-path method's setting"}});
    t.push_back({"SplitNotACount",
                 {{"bad.pbrt", kGoodScene}},
                 render({"--split", "0"}),
                 2,
                 {"--split", "expected auto or a count from 1 to 64, got 0"}});
    t.push_back({"CacheMemoryMalformed",
                 {},
                 {"cache", "build", "--cache-memory", "12Q", "--quiet", "--out", "{dir}/x.vcache"},
                 2,
                 {"--cache-memory 12Q"}});
    t.push_back({"CameraPathDirectory",
                 {{"bad.pbrt", kGoodScene}, {"keys", "", true}},
                 render({"--camera-path", "{dir}/keys"}),
                 2,
                 {"--camera-path"}});
    t.push_back({"DiffNotAnImage",
                 {{"a.exr", "not an image\n"}, {"b.exr", "not either\n"}},
                 {"diff", "{dir}/a.exr", "{dir}/b.exr"},
                 1,
                 {"a.exr"}});
    return t;
}

std::string substitute(std::string s, const std::string& dir) {
    for (size_t at; (at = s.find("{dir}")) != std::string::npos;) s.replace(at, 5, dir);
    return s;
}

class BadInput : public testing::TestWithParam<Case> {};

// compare holds one cache per cached method: two caches that fit alone but not together
// are refused before either is built, naming what asked for them.
TEST(BadInputCompare, CachesThatDoNotFitTogetherAreRefusedFirst) {
    const fs::path dir = freshTempDirForCurrentTest();
    const size_t each = size_t(0.6 * double(physicalMemoryBytes()));
    ProcessResult r = runProcess(
        {viscacheBinary(), "compare", "--integrators", "path,cache-path-b1,cache-path-b2",
         "--cache-memory", std::to_string(each), "--time", "1", "--res", "8x8", "--quiet",
         "--out-dir", (dir / "cmp").string(), "--json", (dir / "cmp.json").string()},
        dir / "stderr.txt");
    ASSERT_FALSE(r.timedOut);
    ASSERT_EQ(r.signal, 0);
    EXPECT_EQ(r.exitCode, 1) << r.stderrText;
    EXPECT_NE(r.stderrText.find("a cache for each of its 2 cached methods"), std::string::npos)
        << r.stderrText;
    EXPECT_FALSE(fs::exists(dir / "cmp.json"));
}

TEST_P(BadInput, ExitStatusAndMessage) {
    const Case& c = GetParam();
    const fs::path dir = freshTempDir("bad_input_" + c.name);
    for (const File& f : c.files) {
        if (f.directory)
            fs::create_directories(dir / f.path);
        else
            writeTextFile(dir / f.path, f.text);
    }
    if (c.prepare) c.prepare(dir);
    std::vector<std::string> argv = {viscacheBinary()};
    for (const std::string& a : c.args) argv.push_back(substitute(a, dir.string()));

    ProcessResult r = runProcess(argv, dir / "stderr.txt", 60.0);
    ASSERT_FALSE(r.timedOut) << "viscache hung on " << c.name << "\n" << r.stderrText;
    ASSERT_EQ(r.signal, 0) << "viscache died of signal " << r.signal << "\n" << r.stderrText;
    EXPECT_EQ(r.exitCode, c.status) << r.stderrText;
    for (const std::string& s : c.stderrHas)
        EXPECT_NE(r.stderrText.find(s), std::string::npos) << "stderr lacks \"" << s << "\":\n"
                                                           << r.stderrText;
    if (c.status != 0) {
        EXPECT_FALSE(r.stderrText.empty());
        EXPECT_FALSE(fs::exists(dir / "out.exr")) << "an image was written despite the error";
    } else if (c.args[0] == "render") {
        EXPECT_TRUE(fs::exists(dir / "out.exr"));
    }
}

INSTANTIATE_TEST_SUITE_P(Table, BadInput, testing::ValuesIn(cases()),
                         [](const testing::TestParamInfo<Case>& info) { return info.param.name; });

}  // namespace
}  // namespace viscache::test
