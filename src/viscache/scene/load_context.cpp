#include "viscache/scene/load_context.h"

#include "viscache/util/log.h"

namespace viscache {

void MissingFiles::throwIfAny() const {
    if (entries.empty()) return;
    std::string message;
    if (entries.size() == 1) {
        message = entries[0].where.toString() + ": referenced file not found: " + entries[0].path;
    } else {
        message = std::to_string(entries.size()) + " referenced files not found:";
        for (const Entry& e : entries) message += "\n  " + e.where.toString() + ": " + e.path;
    }
    message += "\n(--ignore-missing renders without them: missing meshes are skipped, missing "
               "textures become constants)";
    throw MissingFileError(entries[0].path, message);
}

void LoadContext::reportMissing(const SourceLocation& where, const std::string& written,
                                const std::string& fallback) const {
    if (ignoreMissing) {
        warn("{}: referenced file not found: {}; {}", where.toString(), written, fallback);
        return;
    }
    if (!missing) throw MissingFileError(where, written);
    missing->entries.push_back({where, written});
}

}  // namespace viscache
