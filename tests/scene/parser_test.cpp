// The pbrt-v3 grammar: directives reach the ParserTarget with their arguments, parameter
// lists are typed, errors point at file:line:column, and Include follows relative paths.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/temp_files.h"
#include "viscache/scene/parser.h"
#include "viscache/util/log.h"

namespace viscache {
namespace {

namespace fs = std::filesystem;

/// Records every call as one line "name args @file:line:column", plus the parameter sets.
class Recorder final : public ParserTarget {
public:
    std::vector<std::string> calls;
    std::vector<ParamSet> params;
    std::vector<std::string> directories;

    void identity(const DirectiveSite& s) override { add("Identity", s); }
    void translate(double x, double y, double z, const DirectiveSite& s) override {
        add(fmt("Translate {} {} {}", x, y, z), s);
    }
    void scale(double x, double y, double z, const DirectiveSite& s) override {
        add(fmt("Scale {} {} {}", x, y, z), s);
    }
    void rotate(double a, double x, double y, double z, const DirectiveSite& s) override {
        add(fmt("Rotate {} {} {} {}", a, x, y, z), s);
    }
    void lookAt(const double v[9], const DirectiveSite& s) override {
        add(fmt("LookAt {} {} {} {} {} {} {} {} {}", v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8]), s);
    }
    void concatTransform(const double m[16], const DirectiveSite& s) override {
        add(fmt("ConcatTransform {} .. {}", m[0], m[15]), s);
    }
    void transform(const double m[16], const DirectiveSite& s) override {
        add(fmt("Transform {} {} {} {}", m[0], m[12], m[13], m[14]), s);
    }
    void coordinateSystem(const std::string& n, const DirectiveSite& s) override { add("CoordinateSystem " + n, s); }
    void coordSysTransform(const std::string& n, const DirectiveSite& s) override { add("CoordSysTransform " + n, s); }
    void activeTransform(const std::string& w, const DirectiveSite& s) override { add("ActiveTransform " + w, s); }
    void transformTimes(double a, double b, const DirectiveSite& s) override { add(fmt("TransformTimes {} {}", a, b), s); }
    void reverseOrientation(const DirectiveSite& s) override { add("ReverseOrientation", s); }
    void camera(const std::string& t, const ParamSet& p, const DirectiveSite& s) override { add("Camera " + t, s, &p); }
    void film(const std::string& t, const ParamSet& p, const DirectiveSite& s) override { add("Film " + t, s, &p); }
    void sampler(const std::string& t, const ParamSet& p, const DirectiveSite& s) override { add("Sampler " + t, s, &p); }
    void pixelFilter(const std::string& t, const ParamSet& p, const DirectiveSite& s) override { add("PixelFilter " + t, s, &p); }
    void integrator(const std::string& t, const ParamSet& p, const DirectiveSite& s) override { add("Integrator " + t, s, &p); }
    void accelerator(const std::string& t, const ParamSet& p, const DirectiveSite& s) override { add("Accelerator " + t, s, &p); }
    void makeNamedMedium(const std::string& n, const ParamSet& p, const DirectiveSite& s) override { add("MakeNamedMedium " + n, s, &p); }
    void mediumInterface(const std::string& a, const std::string& b, const DirectiveSite& s) override { add("MediumInterface " + a + " " + b, s); }
    void worldBegin(const DirectiveSite& s) override { add("WorldBegin", s); }
    void worldEnd(const DirectiveSite& s) override { add("WorldEnd", s); }
    void attributeBegin(const DirectiveSite& s) override { add("AttributeBegin", s); }
    void attributeEnd(const DirectiveSite& s) override { add("AttributeEnd", s); }
    void transformBegin(const DirectiveSite& s) override { add("TransformBegin", s); }
    void transformEnd(const DirectiveSite& s) override { add("TransformEnd", s); }
    void texture(const std::string& n, const std::string& t, const std::string& c, const ParamSet& p,
                 const DirectiveSite& s) override {
        add("Texture " + n + " " + t + " " + c, s, &p);
    }
    void material(const std::string& t, const ParamSet& p, const DirectiveSite& s) override { add("Material " + t, s, &p); }
    void makeNamedMaterial(const std::string& n, const ParamSet& p, const DirectiveSite& s) override { add("MakeNamedMaterial " + n, s, &p); }
    void namedMaterial(const std::string& n, const DirectiveSite& s) override { add("NamedMaterial " + n, s); }
    void lightSource(const std::string& t, const ParamSet& p, const DirectiveSite& s) override { add("LightSource " + t, s, &p); }
    void areaLightSource(const std::string& t, const ParamSet& p, const DirectiveSite& s) override { add("AreaLightSource " + t, s, &p); }
    void shape(const std::string& t, const ParamSet& p, const DirectiveSite& s) override { add("Shape " + t, s, &p); }
    void objectBegin(const std::string& n, const DirectiveSite& s) override { add("ObjectBegin " + n, s); }
    void objectEnd(const DirectiveSite& s) override { add("ObjectEnd", s); }
    void objectInstance(const std::string& n, const DirectiveSite& s) override { add("ObjectInstance " + n, s); }
    void endOfInput(const DirectiveSite& s) override { add("EOF", s); }

private:
    template <typename... A>
    static std::string fmt(const char* f, A... a) {
        std::string s(f);
        ((s.replace(s.find("{}"), 2, num(a))), ...);
        return s;
    }
    static std::string num(double v) {
        std::ostringstream ss;
        ss << v;
        return ss.str();
    }
    void add(const std::string& what, const DirectiveSite& s, const ParamSet* p = nullptr) {
        calls.push_back(what + " @" + s.location.toString());
        directories.push_back(s.directory);
        if (p) params.push_back(*p);
    }
};

Recorder parse(const std::string& text, const std::string& dir = "") {
    Recorder r;
    parseString(text, "t.pbrt", dir, r);
    return r;
}

std::string errorOf(const std::string& text) {
    try {
        parse(text);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(Parser, DirectivesArriveInOrderWithArgumentsAndLocations) {
    Recorder r = parse(
        "LookAt 0 0 5  0 0 0  0 1 0\n"
        "Camera \"perspective\" \"float fov\" [ 45 ]\n"
        "Translate 1 2 3 Scale [ 2 2 2 ] Rotate 90 0 0 1\n"
        "Transform [ 1 0 0 0 0 1 0 0 0 0 1 0 5 6 7 1 ]\n"
        "WorldBegin\n"
        "  AttributeBegin ReverseOrientation AttributeEnd\n"
        "  Texture \"t\" \"spectrum\" \"checkerboard\"\n"
        "  NamedMaterial \"m\"\n"
        "WorldEnd\n");
    std::vector<std::string> expected = {
        "LookAt 0 0 5 0 0 0 0 1 0 @t.pbrt:1:1",
        "Camera perspective @t.pbrt:2:1",
        "Translate 1 2 3 @t.pbrt:3:1",
        "Scale 2 2 2 @t.pbrt:3:17",
        "Rotate 90 0 0 1 @t.pbrt:3:33",
        "Transform 1 5 6 7 @t.pbrt:4:1",
        "WorldBegin @t.pbrt:5:1",
        "AttributeBegin @t.pbrt:6:3",
        "ReverseOrientation @t.pbrt:6:18",
        "AttributeEnd @t.pbrt:6:37",
        "Texture t spectrum checkerboard @t.pbrt:7:3",
        "NamedMaterial m @t.pbrt:8:3",
        "WorldEnd @t.pbrt:9:1",
        "EOF @t.pbrt:10:1",
    };
    EXPECT_EQ(r.calls, expected);
    ASSERT_EQ(r.params.size(), 2u);
    EXPECT_FLOAT_EQ(r.params[0].getFloat("fov", 0), 45.0f);
    EXPECT_EQ(r.params[0].location.toString(), "t.pbrt:2:1");
    EXPECT_EQ(r.params[0].find("fov")->location.toString(), "t.pbrt:2:22");
}

TEST(Parser, ParameterTypesAndValues) {
    Recorder r = parse(
        "WorldBegin Shape \"trianglemesh\" \"integer indices\" [0 1 2] \"point P\" [0 0 0 1 0 0 0 1 0]\n"
        "  \"bool a\" \"true\" \"bool b\" [ false ] \"string s\" \"x y\" \"texture Kd\" [\"wood\"]\n"
        "  \"spectrum sp\" [300 .2 800 .6] \"rgb L\" [1 2 3] \"float one\" 7\n");
    ASSERT_EQ(r.params.size(), 1u);
    const ParamSet& p = r.params[0];
    EXPECT_EQ(p.getInts("indices"), (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(p.getPoints("P").size(), 3u);
    EXPECT_TRUE(p.getBool("a", false));
    EXPECT_FALSE(p.getBool("b", true));
    EXPECT_EQ(p.getString("s", ""), "x y");
    EXPECT_EQ(p.getTextureName("Kd").value_or(""), "wood");
    EXPECT_FLOAT_EQ(p.getRGB("sp", Color()).g, 0.4f);
    EXPECT_EQ(p.getRGB("L", Color()), Color(1, 2, 3));
    EXPECT_FLOAT_EQ(p.getFloat("one", 0), 7.0f);
    EXPECT_EQ(p.find("b")->location.toString(), "t.pbrt:2:19");
}

TEST(Parser, NamedArgumentsAndOptionalForms) {
    Recorder r = parse(
        "CoordinateSystem \"cam\" CoordSysTransform \"cam\" ActiveTransform EndTime\n"
        "TransformTimes 0 1 MediumInterface \"fog\" MediumInterface \"a\" \"b\"\n"
        "ObjectBegin \"o\" ObjectEnd ObjectInstance \"o\" Translate [ 1 2 3 ]\n");
    ASSERT_EQ(r.calls.size(), 11u);
    EXPECT_EQ(r.calls[2], "ActiveTransform EndTime @t.pbrt:1:48");
    EXPECT_EQ(r.calls[4], "MediumInterface fog fog @t.pbrt:2:20");
    EXPECT_EQ(r.calls[5], "MediumInterface a b @t.pbrt:2:42");
    EXPECT_EQ(r.calls[9], "Translate 1 2 3 @t.pbrt:3:46");
}

TEST(Parser, MalformedInputNamesTheSpot) {
    struct Case { const char* text; const char* where; const char* what; };
    const Case cases[] = {
        {"Translate 1 2", "t.pbrt:1:14", "expected 3 numbers for Translate, got end of file"},
        {"Translate 1 \"a\" 3", "t.pbrt:1:13", "got \"a\""},
        {"Transform [ 1 2 3 ]", "t.pbrt:1:19", "expected 16 numbers for Transform, got ']'"},
        {"Transform [ 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 1 ]", "t.pbrt:1:45", "expected ']'"},
        {"\n  42", "t.pbrt:2:3", "expected a directive, got '42'"},
        {"Camera 5", "t.pbrt:1:8", "expected a camera type of Camera"},
        {"Shape \"sphere\" \"float\" 1", "t.pbrt:1:16", "expected parameter declaration"},
        {"Shape \"sphere\" \"floot radius\" 1", "t.pbrt:1:16", "unknown parameter type 'floot'"},
        {"Shape \"sphere\" \"float radius\" [ 1 \"two\" ]", "t.pbrt:1:35",
         "parameter 'radius' of type 'float' expects numbers, got \"two\""},
        {"Shape \"s\" \"string name\" [ 3 ]", "t.pbrt:1:27", "expects quoted strings"},
        {"Shape \"s\" \"bool b\" \"yes\"", "t.pbrt:1:20", "expects \"true\" or \"false\""},
        // At the bracket, not at the end of the file where the values ran out.
        {"Shape \"s\" \"float r\" [ 1 2\n\n", "t.pbrt:1:21",
         "'[' is never closed (values of parameter 'r')"},
        {"Shape \"s\" \"float r\" WorldBegin", "t.pbrt:1:21", "expected a value for parameter 'r'"},
        {"ActiveTransform Sometimes", "t.pbrt:1:17", "StartTime, EndTime or All"},
    };
    for (const Case& c : cases) {
        std::string msg = errorOf(c.text);
        EXPECT_NE(msg.find(c.where), std::string::npos) << c.text << " -> " << msg;
        EXPECT_NE(msg.find(c.what), std::string::npos) << c.text << " -> " << msg;
    }
}

// pbrt-v4 stops at an unknown directive: a misspelt Shape would otherwise vanish silently.
TEST(Parser, UnknownDirectiveIsAnErrorAtItsLocation) {
    try {
        parse("WorldBegin\n  Frobnicate \"x\" [ 1 2 ]\n");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("t.pbrt:2:3: unknown directive 'Frobnicate'"),
                  std::string::npos)
            << e.what();
    }
}

TEST(Parser, IncludeResolvesAgainstTheIncludingFile) {
    fs::path dir = test::freshTempDir("parser_include");
    test::writeTextFile(dir / "main.pbrt", "WorldBegin\nInclude \"parts/a.pbrt\"\nWorldEnd\n");
    test::writeTextFile(dir / "parts" / "a.pbrt", "Translate 1 0 0\nInclude \"deeper/b.pbrt\"\n");
    test::writeTextFile(dir / "parts" / "deeper" / "b.pbrt", "\n  Scale 2 2 2\n");
    Recorder r;
    parseFile((dir / "main.pbrt").string(), r);
    ASSERT_EQ(r.calls.size(), 5u);
    EXPECT_EQ(r.calls[0], "WorldBegin @" + (dir / "main.pbrt").string() + ":1:1");
    EXPECT_EQ(r.calls[1], "Translate 1 0 0 @" + (dir / "parts" / "a.pbrt").string() + ":1:1");
    EXPECT_EQ(r.calls[2], "Scale 2 2 2 @" + (dir / "parts" / "deeper" / "b.pbrt").string() + ":2:3");
    EXPECT_EQ(r.calls[3], "WorldEnd @" + (dir / "main.pbrt").string() + ":3:1");
    EXPECT_EQ(r.directories[2], (dir / "parts" / "deeper").string());
    EXPECT_EQ(r.directories[3], dir.string());
}

TEST(Parser, IncludeFromStringUsesTheGivenDirectory) {
    fs::path dir = test::freshTempDir("parser_include_string");
    test::writeTextFile(dir / "inc.pbrt", "Identity\n");
    Recorder r = parse("Include \"inc.pbrt\"", dir.string());
    ASSERT_EQ(r.calls.size(), 2u);
    EXPECT_EQ(r.calls[0], "Identity @" + (dir / "inc.pbrt").string() + ":1:1");
}

TEST(Parser, RecursiveIncludeIsAnError) {
    fs::path dir = test::freshTempDir("parser_recursive");
    test::writeTextFile(dir / "a.pbrt", "Identity\nInclude \"b.pbrt\"\n");
    test::writeTextFile(dir / "b.pbrt", "\nInclude \"a.pbrt\"\n");
    Recorder r;
    try {
        parseFile((dir / "a.pbrt").string(), r);
        FAIL() << "recursive Include was accepted";
    } catch (const Error& e) {
        std::string msg = e.what();
        EXPECT_NE(msg.find((dir / "b.pbrt").string() + ":2:1"), std::string::npos) << msg;
        EXPECT_NE(msg.find("recursive Include of 'a.pbrt'"), std::string::npos) << msg;
    }
}

TEST(Parser, SelfIncludeIsAnError) {
    fs::path dir = test::freshTempDir("parser_self");
    test::writeTextFile(dir / "self.pbrt", "Include \"./self.pbrt\"\n");
    Recorder r;
    EXPECT_THROW(parseFile((dir / "self.pbrt").string(), r), Error);
}

TEST(Parser, MissingIncludeIsMissingFileErrorAtTheDirective) {
    try {
        parse("WorldBegin\n Include \"nowhere/x.pbrt\"", test::freshTempDir("parser_missing").string());
        FAIL() << "missing include accepted";
    } catch (const MissingFileError& e) {
        EXPECT_EQ(e.path(), "nowhere/x.pbrt");
        EXPECT_NE(std::string(e.what()).find("t.pbrt:2:2"), std::string::npos) << e.what();
    }
}

TEST(Parser, IncludeDepthIsBounded) {
    fs::path dir = test::freshTempDir("parser_deep");
    for (int i = 0; i < kMaxIncludeDepth + 5; ++i)
        test::writeTextFile(dir / fmt::format("f{}.pbrt", i), fmt::format("Include \"f{}.pbrt\"\n", i + 1));
    Recorder r;
    try {
        parseFile((dir / "f0.pbrt").string(), r);
        FAIL() << "unbounded include chain accepted";
    } catch (const MissingFileError&) {
        FAIL() << "the chain should stop at the depth limit before reaching its end";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("nested deeper than"), std::string::npos) << e.what();
    }
}

TEST(Parser, ParamSetGettersValidateTypeAndCount) {
    Recorder r = parse(
        "Shape \"s\" \"float f\" [1 2] \"integer i\" 3 \"string s\" [\"a\" \"b\"] \"rgb c\" [1 2]\n"
        "  \"spectrum odd\" [400 1 500] \"blackbody bb\" [2000 3] \"point p\" [1 2 3]\n");
    const ParamSet& p = r.params.at(0);
    auto msg = [](auto&& f) {
        try {
            f();
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(msg([&] { p.getFloat("f", 0); }),
              "t.pbrt:1:11: parameter 'f' expects 1 float value, got 2");
    EXPECT_NE(msg([&] { p.getInt("f", 0); }).find("has type 'float', expected 'integer'"), std::string::npos);
    EXPECT_FLOAT_EQ(p.getFloat("i", 0), 3.0f);  // an integer is a valid float
    EXPECT_NE(msg([&] { p.getString("s", ""); }).find("expects 1 string value, got 2"), std::string::npos);
    EXPECT_EQ(p.getStrings("s"), (std::vector<std::string>{"a", "b"}));
    EXPECT_NE(msg([&] { p.getRGB("c", Color()); }).find("expects 3 rgb values, got 2"), std::string::npos);
    EXPECT_NE(msg([&] { p.getRGB("odd", Color()); }).find("(wavelength, value) pairs"), std::string::npos);
    Color bb = p.getRGB("bb", Color());
    EXPECT_NEAR(bb.maxComponent(), 3.0f, 1e-4f);  // normalised, then scaled
    EXPECT_NEAR(bb.r, 3.0f, 1e-4f);               // 2000 K is red
    EXPECT_NE(msg([&] { p.getVector("p", Vec3()); }).find("expected 'vector'"), std::string::npos);
    EXPECT_EQ(p.getPoint("p", Vec3()), Vec3(1, 2, 3));
    EXPECT_FALSE(p.getTextureName("p").has_value());  // a constant, not a texture
    EXPECT_FLOAT_EQ(p.getFloat("absent", 2.5f), 2.5f);
    // Unused parameters warn once, however often warnUnused is called.
    int before = warningCount();
    p.warnUnused("Shape \"s\"");
    int after = warningCount();
    EXPECT_EQ(after - before, 3);  // f (bad count), c, odd were never read successfully
    p.warnUnused("Shape \"s\"");
    EXPECT_EQ(warningCount(), after);
}

}  // namespace
}  // namespace viscache
