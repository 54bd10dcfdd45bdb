#include "viscache/scene/params.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "viscache/util/log.h"

namespace viscache {

namespace {

bool isOneOf(const std::string& type, std::initializer_list<const char*> names) {
    for (const char* n : names)
        if (type == n) return true;
    return false;
}

std::string plural(size_t n, const std::string& word) {
    return fmt::format("{} {} value{}", n, word, n == 1 ? "" : "s");
}

[[noreturn]] void throwType(const Param& p, const std::string& expected) {
    throw Error(p.location, fmt::format("parameter '{}' has type '{}', expected {}", p.name,
                                        p.type, expected));
}

/// Values held by a parameter, whatever their kind (for count messages).
size_t valueCount(const Param& p) {
    return p.numbers.size() + p.strings.size() + p.bools.size();
}

void expectCount(const Param& p, size_t n, const std::string& word) {
    if (valueCount(p) != n || (word != "string" && p.numbers.size() != n))
        throw Error(p.location, fmt::format("parameter '{}' expects {}, got {}", p.name,
                                            plural(n, word), valueCount(p)));
}

void expectMultiple(const Param& p, size_t k, const std::string& what) {
    if (!p.strings.empty() || !p.bools.empty() || p.numbers.size() % k != 0)
        throw Error(p.location, fmt::format("parameter '{}' expects {}, got {} values", p.name,
                                            what, valueCount(p)));
}

/// `v` as a float; values past float's range would become infinities deep in the renderer.
float toFloat(const Param& p, double v) {
    if (std::abs(v) > double(std::numeric_limits<float>::max()))
        throw Error(p.location, fmt::format("parameter '{}': value {} is out of the range of a "
                                            "float", p.name, v));
    return float(v);
}

int toInt(const Param& p, double v) {
    if (v != std::floor(v) || v < double(std::numeric_limits<int>::min()) ||
        v > double(std::numeric_limits<int>::max()))
        throw Error(p.location,
                    fmt::format("parameter '{}' expects integer values, got {}", p.name, v));
    return int(v);
}

/// CIE 1931 colour matching functions, multi-lobe Gaussian fit of Wyman, Sloan and Shirley
/// (JCGT 2013): accurate enough to turn a blackbody spectrum into a colour.
Vec3 cieXyz(double lambdaNm) {
    auto g = [](double x, double mu, double s1, double s2) {
        double t = (x - mu) / (x < mu ? s1 : s2);
        return std::exp(-0.5 * t * t);
    };
    double x = 1.056 * g(lambdaNm, 599.8, 37.9, 31.0) + 0.362 * g(lambdaNm, 442.0, 16.0, 26.7) -
               0.065 * g(lambdaNm, 501.1, 20.4, 26.2);
    double y = 0.821 * g(lambdaNm, 568.8, 46.9, 40.5) + 0.286 * g(lambdaNm, 530.9, 16.3, 31.1);
    double z = 1.217 * g(lambdaNm, 437.0, 11.8, 36.0) + 0.681 * g(lambdaNm, 459.0, 26.0, 13.8);
    return {float(x), float(y), float(z)};
}

/// Linear sRGB of a blackbody at `kelvin`, normalised so its largest component is 1 (pbrt
/// normalises blackbody emitters too, so "L" sets brightness and the temperature sets hue).
Color blackbodyRgb(double kelvin) {
    if (!(kelvin > 0)) return Color(0.0f);
    constexpr double c = 299792458.0, h = 6.62606957e-34, kb = 1.3806488e-23;
    double X = 0, Y = 0, Z = 0;
    for (int l = 360; l <= 830; l += 5) {
        double lm = l * 1e-9;
        double le = (2 * h * c * c) / (std::pow(lm, 5) * (std::exp((h * c) / (lm * kb * kelvin)) - 1));
        Vec3 xyz = cieXyz(l);
        X += le * xyz.x;
        Y += le * xyz.y;
        Z += le * xyz.z;
    }
    Color rgb(float(3.2404542 * X - 1.5371385 * Y - 0.4985314 * Z),
              float(-0.9692660 * X + 1.8760108 * Y + 0.0415560 * Z),
              float(0.0556434 * X - 0.2040259 * Y + 1.0572252 * Z));
    rgb = Color(std::max(rgb.r, 0.0f), std::max(rgb.g, 0.0f), std::max(rgb.b, 0.0f));
    float m = rgb.maxComponent();
    return m > 0 ? rgb / m : Color(0.0f);
}

}  // namespace

void ParamSet::add(Param p) {
    // pbrt-v3 semantics: a later declaration of the same name replaces the earlier one.
    for (Param& q : m_params)
        if (q.name == p.name) {
            q = std::move(p);
            return;
        }
    m_params.push_back(std::move(p));
}

bool ParamSet::has(const std::string& name) const { return find(name) != nullptr; }

const Param* ParamSet::find(const std::string& name) const {
    for (const Param& p : m_params)
        if (p.name == name) return &p;
    return nullptr;
}

std::string ParamSet::typeOf(const std::string& name) const {
    const Param* p = find(name);
    return p ? p->type : std::string();
}

float ParamSet::getFloat(const std::string& name, float def) const {
    const Param* p = find(name);
    if (!p) return def;
    // An integer is a valid float; the reverse would silently truncate.
    if (!isOneOf(p->type, {"float", "integer"})) throwType(*p, "'float'");
    expectCount(*p, 1, "float");
    p->used = true;
    return toFloat(*p, p->numbers[0]);
}

int ParamSet::getInt(const std::string& name, int def) const {
    const Param* p = find(name);
    if (!p) return def;
    if (p->type != "integer") throwType(*p, "'integer'");
    expectCount(*p, 1, "integer");
    p->used = true;
    return toInt(*p, p->numbers[0]);
}

bool ParamSet::getBool(const std::string& name, bool def) const {
    const Param* p = find(name);
    if (!p) return def;
    if (p->type != "bool") throwType(*p, "'bool'");
    if (valueCount(*p) != 1)
        throw Error(p->location, fmt::format("parameter '{}' expects 1 bool value, got {}",
                                             p->name, valueCount(*p)));
    bool value;
    if (!p->bools.empty()) {
        value = p->bools[0];
    } else if (!p->strings.empty() && (p->strings[0] == "true" || p->strings[0] == "false")) {
        // Hand-built sets may keep pbrt-v3's quoted "true"/"false" as strings.
        value = p->strings[0] == "true";
    } else {
        throw Error(p->location,
                    fmt::format("parameter '{}' expects \"true\" or \"false\"", p->name));
    }
    p->used = true;
    return value;
}

std::string ParamSet::getString(const std::string& name, const std::string& def) const {
    const Param* p = find(name);
    if (!p) return def;
    if (p->type != "string") throwType(*p, "'string'");
    if (p->strings.size() != 1 || valueCount(*p) != 1)
        throw Error(p->location, fmt::format("parameter '{}' expects 1 string value, got {}",
                                             p->name, valueCount(*p)));
    p->used = true;
    return p->strings[0];
}

Vec3 ParamSet::getPoint(const std::string& name, Vec3 def) const {
    const Param* p = find(name);
    if (!p) return def;
    if (!isOneOf(p->type, {"point", "point3"})) throwType(*p, "'point'");
    expectCount(*p, 3, "point");
    p->used = true;
    return {toFloat(*p, p->numbers[0]), toFloat(*p, p->numbers[1]), toFloat(*p, p->numbers[2])};
}

Vec3 ParamSet::getVector(const std::string& name, Vec3 def) const {
    const Param* p = find(name);
    if (!p) return def;
    if (!isOneOf(p->type, {"vector", "vector3", "normal", "normal3"})) throwType(*p, "'vector'");
    expectCount(*p, 3, "vector");
    p->used = true;
    return {toFloat(*p, p->numbers[0]), toFloat(*p, p->numbers[1]), toFloat(*p, p->numbers[2])};
}

Color ParamSet::getRGB(const std::string& name, Color def) const {
    const Param* p = find(name);
    if (!p) return def;
    if (isOneOf(p->type, {"rgb", "color"})) {
        expectCount(*p, 3, "rgb");
        p->used = true;
        return Color(toFloat(*p, p->numbers[0]), toFloat(*p, p->numbers[1]),
                     toFloat(*p, p->numbers[2]));
    }
    if (p->type == "spectrum") {
        if (!p->strings.empty()) {
            // Named spectrum files (e.g. "spds/Cu.eta.spd") would need the scene directory and
            // a spectral pipeline; a constant is the honest fallback in an RGB renderer.
            warn("{}: spectrum file '{}' for parameter '{}' is not supported; using the default",
                 p->location.toString(), p->strings[0], p->name);
            p->used = true;
            return def;
        }
        if (p->numbers.size() == 1) {
            p->used = true;
            return Color(toFloat(*p, p->numbers[0]));
        }
        if (p->numbers.empty() || p->numbers.size() % 2 != 0)
            throw Error(p->location,
                        fmt::format("parameter '{}' expects (wavelength, value) pairs, got {} "
                                    "values",
                                    p->name, valueCount(*p)));
        // Grey at the spectrum's mean value: an RGB renderer has no better cheap answer.
        double sum = 0;
        for (size_t i = 1; i < p->numbers.size(); i += 2) sum += p->numbers[i];
        p->used = true;
        return Color(float(sum / double(p->numbers.size() / 2)));
    }
    if (p->type == "blackbody") {
        // pbrt-v3 writes (temperature, scale) pairs; pbrt-v4 a single temperature.
        if (p->numbers.size() != 1 && p->numbers.size() != 2)
            throw Error(p->location,
                        fmt::format("parameter '{}' expects a temperature and optional scale "
                                    "(1 or 2 values), got {}",
                                    p->name, valueCount(*p)));
        float scale = p->numbers.size() == 2 ? toFloat(*p, p->numbers[1]) : 1.0f;
        p->used = true;
        return blackbodyRgb(p->numbers[0]) * scale;
    }
    throwType(*p, "'rgb', 'spectrum' or 'blackbody'");
}

std::optional<std::string> ParamSet::getTextureName(const std::string& name) const {
    const Param* p = find(name);
    // A constant given for a texturable parameter is not an error here: the caller then
    // reads it with getRGB/getFloat.
    if (!p || p->type != "texture") return std::nullopt;
    if (p->strings.size() != 1 || valueCount(*p) != 1)
        throw Error(p->location, fmt::format("parameter '{}' expects 1 texture name, got {}",
                                             p->name, valueCount(*p)));
    p->used = true;
    return p->strings[0];
}

std::vector<float> ParamSet::getFloats(const std::string& name) const {
    const Param* p = find(name);
    if (!p) return {};
    if (!isOneOf(p->type, {"float", "integer"})) throwType(*p, "'float'");
    expectMultiple(*p, 1, "float values");
    p->used = true;
    std::vector<float> out;
    out.reserve(p->numbers.size());
    for (double v : p->numbers) out.push_back(toFloat(*p, v));
    return out;
}

std::vector<int> ParamSet::getInts(const std::string& name) const {
    const Param* p = find(name);
    if (!p) return {};
    if (p->type != "integer") throwType(*p, "'integer'");
    expectMultiple(*p, 1, "integer values");
    std::vector<int> out;
    out.reserve(p->numbers.size());
    for (double v : p->numbers) out.push_back(toInt(*p, v));
    p->used = true;
    return out;
}

std::vector<Vec3> ParamSet::getPoints(const std::string& name) const {
    const Param* p = find(name);
    if (!p) return {};
    if (!isOneOf(p->type, {"point", "point3"})) throwType(*p, "'point'");
    expectMultiple(*p, 3, "a multiple of 3 numbers (x y z triples)");
    std::vector<Vec3> out;
    out.reserve(p->numbers.size() / 3);
    for (size_t i = 0; i + 2 < p->numbers.size(); i += 3)
        out.emplace_back(toFloat(*p, p->numbers[i]), toFloat(*p, p->numbers[i + 1]),
                         toFloat(*p, p->numbers[i + 2]));
    p->used = true;
    return out;
}

std::vector<Vec3> ParamSet::getNormals(const std::string& name) const {
    const Param* p = find(name);
    if (!p) return {};
    if (!isOneOf(p->type, {"normal", "normal3"})) throwType(*p, "'normal'");
    expectMultiple(*p, 3, "a multiple of 3 numbers (x y z triples)");
    std::vector<Vec3> out;
    out.reserve(p->numbers.size() / 3);
    for (size_t i = 0; i + 2 < p->numbers.size(); i += 3)
        out.emplace_back(toFloat(*p, p->numbers[i]), toFloat(*p, p->numbers[i + 1]),
                         toFloat(*p, p->numbers[i + 2]));
    p->used = true;
    return out;
}

std::vector<std::string> ParamSet::getStrings(const std::string& name) const {
    const Param* p = find(name);
    if (!p) return {};
    if (p->type != "string") throwType(*p, "'string'");
    if (!p->numbers.empty() || !p->bools.empty())
        throw Error(p->location, fmt::format("parameter '{}' expects string values", p->name));
    p->used = true;
    return p->strings;
}

void ParamSet::warnUnused(const std::string& context) const {
    for (const Param& p : m_params)
        if (!p.used) {
            warn("{}: unknown parameter '{}' for {}", p.location.toString(), p.name, context);
            p.used = true;  // so a second call (factory, then builder) does not repeat it
        }
}

}  // namespace viscache
