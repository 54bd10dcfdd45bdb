// Fuzzes the pbrt-v3 tokenizer, parser and scene builder through loadPbrtString, the entry
// point `viscache render` uses for scene text. A viscache::Error (bad input, reported with
// its location) is the expected outcome of malformed input; anything else (a crash, a
// sanitizer report, an uncaught exception, a hang) is a bug.

#include <cstddef>
#include <cstdint>
#include <string>

#include "viscache/scene/scene_loader.h"
#include "viscache/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    // Relative Include / plymesh / imagemap names resolve against a directory that does not
    // exist, so the input alone decides what is read (absolute paths still may be, and end
    // in the same Errors as any bad file).
    viscache::LoadOptions options;
    options.ignoreMissing = (size % 2) == 1;  // both ways of treating absent files
    try {
        viscache::Scene scene =
            viscache::loadPbrtString(text, "<fuzz>", "/nonexistent-viscache-fuzz", options);
    } catch (const viscache::Error&) {
    }
    return 0;
}
