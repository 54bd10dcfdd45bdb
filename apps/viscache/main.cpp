// viscache: progressive visibility caching for fast indirect illumination.
#include <cstdio>
#include <exception>

#include "commands.h"
#include "viscache/util/error.h"
#include "viscache/util/simd.h"

int main(int argc, char** argv) {
    CLI::App app{"viscache: a renderer that caches visibility for fast indirect illumination"};
    app.require_subcommand(1);
    app.set_version_flag("--version", [] {
        return "viscache " VISCACHE_VERSION " (SIMD kernels: " + viscache::simdTarget() + ")";
    });
    int exitCode = 0;
    viscache::cli::addRenderCommand(app, exitCode);
    viscache::cli::addDiffCommand(app, exitCode);
    viscache::cli::addBenchCommand(app, exitCode);
    viscache::cli::addCompareCommand(app, exitCode);
    viscache::cli::addCacheCommand(app, exitCode);
    viscache::cli::addViewCommand(app, exitCode);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version exit 0; every usage error exits 2, whatever CLI11's code.
        return app.exit(e) == 0 ? 0 : 2;
    } catch (const viscache::cli::UsageError& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 2;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "error: out of memory\n");
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
    return exitCode;
}
