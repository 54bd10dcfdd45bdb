#pragma once
// What the viewer's panel sets, by the names `view --script`'s `set KEY VALUE` uses
// (docs/viewer.md). Settings that change the render restart the accumulation; display
// settings (exposure, tone mapping, overlay) only change what is shown.

#include <string>
#include <vector>

namespace viscache::view {

enum class ToneMap { kClamp, kReinhard, kAces };
enum class Overlay { kOff, kImportance, kUtility };

/// What the render depends on: a change restarts the accumulation. Every field takes part
/// in the comparison, so a new one cannot be forgotten there.
struct RenderChoices {
    std::string integrator = "path";     ///< path, cache-path or ir
    int cacheFromBounce = 2;             ///< cache-path: 1 or 2
    std::string lookup = "snap";         ///< cache-path: snap, snap-paper, march or oracle
    std::string cacheShadowRays = "unchecked";  ///< cache-path: unchecked, on or off (render's)
    std::string irVisibility = "cache";  ///< ir: exact, shadowmap or cache
    int vpls = 100;                      ///< ir: light paths per frame
    int maxDepth = -1;                   ///< bounces (negative: the scene's)
    // The cache
    float alpha = 0.5f;  ///< importance weight (SPEC 5)
    int records = 4000;  ///< capacity; a change rebuilds the cache
    /// refinement steps per pass (negative: cache-path's RefinementBudget, ir 1)
    int refineSteps = -1;

    bool operator==(const RenderChoices&) const = default;
};

/// The viewer's settings: the render's, and the display's, which only change how the
/// image is shown.
struct ViewSettings : RenderChoices {
    float exposure = 0.0f;  ///< stops
    ToneMap toneMap = ToneMap::kClamp;
    Overlay overlay = Overlay::kOff;
    float speed = 0.0f;  ///< fly speed: world units per second (0: a fifth of the scene's size)

    /// True when `o` renders a different image (the accumulation restarts).
    bool rendersDifferently(const ViewSettings& o) const {
        return !(static_cast<const RenderChoices&>(*this) == static_cast<const RenderChoices&>(o));
    }
    /// True when `o` needs a new cache (its record count differs).
    bool needsNewCache(const ViewSettings& o) const { return records != o.records; }
};

/// Sets `key` to `value` as `set KEY VALUE` does; Error naming the key and the values it takes.
void setViewSetting(ViewSettings& settings, const std::string& key, const std::string& value);
/// The keys setViewSetting takes, for help and messages.
std::vector<std::string> viewSettingKeys();

std::string toString(ToneMap t);
std::string toString(Overlay o);
/// "importance", "utility" or "off"; Error otherwise.
Overlay parseOverlay(const std::string& s);

}  // namespace viscache::view
