#include "viscache/scene/parser.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <vector>

#include "viscache/scene/tokenizer.h"

namespace viscache {

namespace {

namespace fs = std::filesystem;

bool isBoolWord(const Token& t) {
    return (t.kind == TokenKind::Identifier || t.kind == TokenKind::String) &&
           (t.text == "true" || t.text == "false");
}

[[noreturn]] void expected(const Token& got, const std::string& what) {
    throw Error(got.location, fmt::format("expected {}, got {}", what, got.describe()));
}

std::string expectString(Tokenizer& in, const std::string& what) {
    Token t = in.next();
    if (t.kind != TokenKind::String) expected(t, what);
    return t.text;
}

double expectNumber(Tokenizer& in, const std::string& what) {
    Token t = in.next();
    if (t.kind != TokenKind::Number) expected(t, what);
    return t.number;
}

/// Reads `n` numbers, bracketed or bare (pbrt-v3 writes `Transform [ ... ]`, people also
/// write `Translate 1 2 3`; both are accepted for every numeric directive).
void readNumbers(Tokenizer& in, double* out, int n, const std::string& directive) {
    bool bracketed = in.peek().kind == TokenKind::LeftBracket;
    if (bracketed) in.next();
    for (int i = 0; i < n; ++i)
        out[i] = expectNumber(in, fmt::format("{} numbers for {}", n, directive));
    if (bracketed) {
        Token t = in.next();
        if (t.kind != TokenKind::RightBracket)
            expected(t, fmt::format("']' after {} numbers of {}", n, directive));
    }
}

enum class ValueKind { Numbers, Strings, Bools, NumbersOrStrings };

/// How the values of a declared parameter type are stored; false for unknown types.
bool valueKindOf(const std::string& type, ValueKind& kind) {
    static const char* numeric[] = {"integer", "float",  "point2", "vector2", "point3",
                                    "vector3", "normal3", "point", "vector",  "normal",
                                    "color",   "rgb",    "xyz",    "blackbody"};
    for (const char* t : numeric)
        if (type == t) {
            kind = ValueKind::Numbers;
            return true;
        }
    if (type == "string" || type == "texture") {
        kind = ValueKind::Strings;
        return true;
    }
    if (type == "bool") {
        kind = ValueKind::Bools;
        return true;
    }
    if (type == "spectrum") {  // (lambda, value) pairs or the name of a .spd file
        kind = ValueKind::NumbersOrStrings;
        return true;
    }
    return false;
}

void addValue(Param& p, ValueKind kind, const Token& v) {
    auto mismatch = [&](const char* want) {
        throw Error(v.location, fmt::format("parameter '{}' of type '{}' expects {}, got {}",
                                            p.name, p.type, want, v.describe()));
    };
    switch (kind) {
        case ValueKind::Numbers:
            if (v.kind != TokenKind::Number) mismatch("numbers");
            p.numbers.push_back(v.number);
            break;
        case ValueKind::Strings:
            if (v.kind != TokenKind::String) mismatch("quoted strings");
            p.strings.push_back(v.text);
            break;
        case ValueKind::Bools:
            if (!isBoolWord(v)) mismatch("\"true\" or \"false\"");
            p.bools.push_back(v.text == "true");
            break;
        case ValueKind::NumbersOrStrings:
            if (v.kind == TokenKind::Number && p.strings.empty()) {
                p.numbers.push_back(v.number);
            } else if (v.kind == TokenKind::String && p.numbers.empty() && p.strings.empty()) {
                p.strings.push_back(v.text);
            } else {
                mismatch("numbers or one file name");
            }
            break;
    }
}

bool isValueToken(const Token& t) {
    return t.kind == TokenKind::Number || t.kind == TokenKind::String || isBoolWord(t);
}

/// Reads `"type name" value` pairs until the next directive.
ParamSet readParams(Tokenizer& in, const SourceLocation& directive) {
    ParamSet set;
    set.location = directive;
    while (in.peek().kind == TokenKind::String) {
        Token decl = in.next();
        std::istringstream words(decl.text);
        std::string type, name, extra;
        if (!(words >> type >> name) || (words >> extra))
            throw Error(decl.location,
                        fmt::format("expected parameter declaration \"type name\", got {}",
                                    decl.describe()));
        Param p;
        p.type = type;
        p.name = name;
        p.location = decl.location;
        ValueKind kind;
        if (!valueKindOf(type, kind))
            throw Error(decl.location,
                        fmt::format("unknown parameter type '{}' for '{}'", type, name));
        if (in.peek().kind == TokenKind::LeftBracket) {
            const Token open = in.next();
            while (true) {
                Token v = in.next();
                if (v.kind == TokenKind::RightBracket) break;
                // Pointing at the bracket finds the spot; "got end of file" would not.
                if (v.kind == TokenKind::End)
                    throw Error(open.location,
                                fmt::format("'[' is never closed (values of parameter '{}')",
                                            name));
                if (!isValueToken(v))
                    expected(v, fmt::format("a value or ']' for parameter '{}'", name));
                addValue(p, kind, v);
            }
        } else {
            Token v = in.next();
            if (!isValueToken(v)) expected(v, fmt::format("a value for parameter '{}'", name));
            addValue(p, kind, v);
        }
        set.add(std::move(p));
    }
    return set;
}

std::string directoryOf(const std::string& path) {
    return fs::path(path).parent_path().string();
}

class Parser {
public:
    explicit Parser(ParserTarget& target) : m_target(target) {}

    void parse(Tokenizer& in, const std::string& directory, bool topLevel) {
        while (true) {
            Token t = in.next();
            if (t.kind == TokenKind::End) {
                if (topLevel) m_target.endOfInput({t.location, directory});
                return;
            }
            if (t.kind != TokenKind::Identifier) expected(t, "a directive");
            directive(in, t, {t.location, directory});
        }
    }

    /// Include/Import: the path is relative to the including file's directory.
    void include(const std::string& written, const DirectiveSite& site) {
        if (int(m_stack.size()) >= kMaxIncludeDepth)
            throw Error(site.location,
                        fmt::format("Include nested deeper than {} files", kMaxIncludeDepth));
        std::string path = written;
        if (!fs::path(path).is_absolute() && !site.directory.empty())
            path = (fs::path(site.directory) / path).string();
        if (!fs::exists(path)) throw MissingFileError(site.location, written);
        std::string key = fs::weakly_canonical(path).string();
        if (std::find(m_stack.begin(), m_stack.end(), key) != m_stack.end())
            throw Error(site.location, fmt::format("recursive Include of '{}'", written));
        Tokenizer sub = Tokenizer::fromFile(path, site.location);
        m_stack.push_back(key);
        parse(sub, directoryOf(path), false);
        m_stack.pop_back();
    }

    /// Registers the top-level file so that including it again is seen as recursion.
    void pushFile(const std::string& path) { m_stack.push_back(fs::weakly_canonical(path).string()); }

private:
    void directive(Tokenizer& in, const Token& t, const DirectiveSite& site) {
        const std::string& d = t.text;
        ParserTarget& out = m_target;
        auto str = [&](const char* what) { return expectString(in, fmt::format("{} of {}", what, d)); };
        double v[16];
        if (d == "Identity") {
            out.identity(site);
        } else if (d == "Translate") {
            readNumbers(in, v, 3, d);
            out.translate(v[0], v[1], v[2], site);
        } else if (d == "Scale") {
            readNumbers(in, v, 3, d);
            out.scale(v[0], v[1], v[2], site);
        } else if (d == "Rotate") {
            readNumbers(in, v, 4, d);
            out.rotate(v[0], v[1], v[2], v[3], site);
        } else if (d == "LookAt") {
            readNumbers(in, v, 9, d);
            out.lookAt(v, site);
        } else if (d == "ConcatTransform") {
            readNumbers(in, v, 16, d);
            out.concatTransform(v, site);
        } else if (d == "Transform") {
            readNumbers(in, v, 16, d);
            out.transform(v, site);
        } else if (d == "CoordinateSystem") {
            out.coordinateSystem(str("a name"), site);
        } else if (d == "CoordSysTransform") {
            out.coordSysTransform(str("a name"), site);
        } else if (d == "ActiveTransform") {
            Token w = in.next();
            if (w.kind != TokenKind::Identifier || (w.text != "StartTime" && w.text != "EndTime" && w.text != "All"))
                expected(w, "StartTime, EndTime or All after ActiveTransform");
            out.activeTransform(w.text, site);
        } else if (d == "TransformTimes") {
            readNumbers(in, v, 2, d);
            out.transformTimes(v[0], v[1], site);
        } else if (d == "ReverseOrientation") {
            out.reverseOrientation(site);
        } else if (d == "Camera") {
            std::string type = str("a camera type");
            out.camera(type, readParams(in, site.location), site);
        } else if (d == "Film") {
            std::string type = str("a film type");
            out.film(type, readParams(in, site.location), site);
        } else if (d == "Sampler") {
            std::string type = str("a sampler type");
            out.sampler(type, readParams(in, site.location), site);
        } else if (d == "PixelFilter") {
            std::string type = str("a filter type");
            out.pixelFilter(type, readParams(in, site.location), site);
        } else if (d == "Integrator") {
            std::string type = str("an integrator type");
            out.integrator(type, readParams(in, site.location), site);
        } else if (d == "Accelerator") {
            std::string type = str("an accelerator type");
            out.accelerator(type, readParams(in, site.location), site);
        } else if (d == "MakeNamedMedium") {
            std::string name = str("a medium name");
            out.makeNamedMedium(name, readParams(in, site.location), site);
        } else if (d == "MediumInterface") {
            std::string inside = str("a medium name");
            std::string outside = inside;
            if (in.peek().kind == TokenKind::String) outside = in.next().text;
            out.mediumInterface(inside, outside, site);
        } else if (d == "WorldBegin") {
            out.worldBegin(site);
        } else if (d == "WorldEnd") {
            out.worldEnd(site);
        } else if (d == "AttributeBegin") {
            out.attributeBegin(site);
        } else if (d == "AttributeEnd") {
            out.attributeEnd(site);
        } else if (d == "TransformBegin") {
            out.transformBegin(site);
        } else if (d == "TransformEnd") {
            out.transformEnd(site);
        } else if (d == "Texture") {
            std::string name = str("a texture name");
            std::string type = str("a texture type");
            std::string cls = str("a texture class");
            out.texture(name, type, cls, readParams(in, site.location), site);
        } else if (d == "Material") {
            std::string type = str("a material type");
            out.material(type, readParams(in, site.location), site);
        } else if (d == "MakeNamedMaterial") {
            std::string name = str("a material name");
            out.makeNamedMaterial(name, readParams(in, site.location), site);
        } else if (d == "NamedMaterial") {
            out.namedMaterial(str("a material name"), site);
        } else if (d == "LightSource") {
            std::string type = str("a light type");
            out.lightSource(type, readParams(in, site.location), site);
        } else if (d == "AreaLightSource") {
            std::string type = str("an area light type");
            out.areaLightSource(type, readParams(in, site.location), site);
        } else if (d == "Shape") {
            std::string type = str("a shape type");
            out.shape(type, readParams(in, site.location), site);
        } else if (d == "ObjectBegin") {
            out.objectBegin(str("an object name"), site);
        } else if (d == "ObjectEnd") {
            out.objectEnd(site);
        } else if (d == "ObjectInstance") {
            out.objectInstance(str("an object name"), site);
        } else if (d == "Include" || d == "Import") {
            include(str("a file name"), site);
        } else {
            // pbrt-v4 stops here too: a misspelt directive would silently drop what it holds.
            throw Error(site.location, fmt::format("unknown directive '{}'", d));
        }
    }

    ParserTarget& m_target;
    std::vector<std::string> m_stack;  ///< canonical paths of the files being read
};

}  // namespace

void parseFile(const std::string& path, ParserTarget& target) {
    Tokenizer in = Tokenizer::fromFile(path);
    Parser parser(target);
    parser.pushFile(path);
    parser.parse(in, directoryOf(path), true);
}

void parseString(const std::string& text, const std::string& name, const std::string& directory,
                 ParserTarget& target) {
    Tokenizer in(text, name);
    Parser parser(target);
    parser.parse(in, directory, true);
}

}  // namespace viscache
