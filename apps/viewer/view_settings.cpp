#include "view_settings.h"

#include <charconv>
#include <functional>
#include <map>

#include "viscache/util/error.h"

namespace viscache::view {

namespace {

/// One of `names`, or Error.
std::string oneOf(const std::string& key, const std::string& value,
                  std::initializer_list<const char*> names) {
    std::string list;
    for (const char* n : names) {
        if (value == n) return value;
        list += list.empty() ? n : std::string(", ") + n;
    }
    throw Error("set " + key + " " + value + ": expected one of " + list);
}

template <typename T>
T number(const std::string& key, const std::string& value, T lo, T hi) {
    T v{};
    const char* end = value.data() + value.size();
    auto [ptr, ec] = std::from_chars(value.data(), end, v);
    if (ec != std::errc() || ptr != end || !(v >= lo && v <= hi))
        throw Error("set " + key + " " + value + ": expected a number from " + std::to_string(lo) +
                    " to " + std::to_string(hi));
    return v;
}

using Setter = std::function<void(ViewSettings&, const std::string& key, const std::string& v)>;

const std::map<std::string, Setter>& setters() {
    static const std::map<std::string, Setter> table = {
        {"integrator",
         [](ViewSettings& s, auto& k, auto& v) {
             s.integrator = oneOf(k, v, {"path", "cache-path", "ir"});
         }},
        {"bounce",
         [](ViewSettings& s, auto& k, auto& v) { s.cacheFromBounce = number(k, v, 1, 2); }},
        {"lookup",
         [](ViewSettings& s, auto& k, auto& v) {
             s.lookup = oneOf(k, v, {"snap", "snap-paper", "march", "oracle"});
         }},
        {"cache-shadow-rays",
         [](ViewSettings& s, auto& k, auto& v) {
             s.cacheShadowRays = oneOf(k, v, {"unchecked", "on", "off"});
         }},
        {"ir-visibility",
         [](ViewSettings& s, auto& k, auto& v) {
             s.irVisibility = oneOf(k, v, {"exact", "shadowmap", "cache"});
         }},
        {"vpls", [](ViewSettings& s, auto& k, auto& v) { s.vpls = number(k, v, 1, 1 << 20); }},
        {"max-depth",
         [](ViewSettings& s, auto& k, auto& v) { s.maxDepth = number(k, v, 0, 1000); }},
        {"alpha", [](ViewSettings& s, auto& k, auto& v) { s.alpha = number(k, v, 0.0f, 1.0f); }},
        {"records",
         [](ViewSettings& s, auto& k, auto& v) { s.records = number(k, v, 16, 1000000); }},
        {"refine-steps",
         [](ViewSettings& s, auto& k, auto& v) { s.refineSteps = number(k, v, -1, 10000); }},
        {"exposure",
         [](ViewSettings& s, auto& k, auto& v) { s.exposure = number(k, v, -20.0f, 20.0f); }},
        {"tone-map",
         [](ViewSettings& s, auto& k, auto& v) {
             const std::string t = oneOf(k, v, {"clamp", "reinhard", "aces"});
             s.toneMap = t == "clamp"      ? ToneMap::kClamp
                         : t == "reinhard" ? ToneMap::kReinhard
                                           : ToneMap::kAces;
         }},
        {"overlay", [](ViewSettings& s, auto&, auto& v) { s.overlay = parseOverlay(v); }},
        {"speed", [](ViewSettings& s, auto& k, auto& v) { s.speed = number(k, v, 0.0f, 1e6f); }},
    };
    return table;
}

}  // namespace

void setViewSetting(ViewSettings& settings, const std::string& key, const std::string& value) {
    auto it = setters().find(key);
    if (it == setters().end()) {
        std::string keys;
        for (const std::string& k : viewSettingKeys()) keys += (keys.empty() ? "" : ", ") + k;
        throw Error("set " + key + ": unknown setting (available: " + keys + ")");
    }
    it->second(settings, key, value);
}

std::vector<std::string> viewSettingKeys() {
    std::vector<std::string> keys;
    for (const auto& [k, _] : setters()) keys.push_back(k);
    return keys;
}

std::string toString(ToneMap t) {
    return t == ToneMap::kClamp ? "clamp" : t == ToneMap::kReinhard ? "reinhard" : "aces";
}

std::string toString(Overlay o) {
    return o == Overlay::kOff ? "off" : o == Overlay::kImportance ? "importance" : "utility";
}

Overlay parseOverlay(const std::string& s) {
    if (s == "off") return Overlay::kOff;
    if (s == "importance") return Overlay::kImportance;
    if (s == "utility") return Overlay::kUtility;
    throw Error("overlay " + s + ": expected importance, utility or off");
}

}  // namespace viscache::view
