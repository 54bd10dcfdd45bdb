#include "support/scenes.h"

#include <cstdlib>
#include <filesystem>

namespace viscache::test {

std::optional<std::string> scenesDirectory() {
    namespace fs = std::filesystem;
    if (const char* env = std::getenv("VISCACHE_SCENES"); env && *env) {
        if (fs::is_directory(env)) return std::string(env);
        return std::nullopt;
    }
    fs::path candidate = fs::path(VISCACHE_SOURCE_DIR) / ".." / "shared" / "scenes";
    if (fs::is_directory(candidate)) return fs::weakly_canonical(candidate).string();
    return std::nullopt;
}

std::optional<std::string> sharedScene(const std::string& name, const std::string& file) {
    auto dir = scenesDirectory();
    if (!dir) return std::nullopt;
    std::filesystem::path p = std::filesystem::path(*dir) / name / file;
    if (!std::filesystem::exists(p)) return std::nullopt;
    return p.string();
}

}  // namespace viscache::test
