#include "viscache/util/memory.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <limits>

#include "viscache/util/error.h"

namespace viscache {

size_t physicalMemoryBytes() {
    long pages = sysconf(_SC_PHYS_PAGES), pageSize = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && pageSize > 0 ? size_t(pages) * size_t(pageSize)
                                     : std::numeric_limits<size_t>::max();
}

size_t residentBytes() {
    std::FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f) return 0;
    unsigned long long pages = 0, resident = 0;
    const bool ok = std::fscanf(f, "%llu %llu", &pages, &resident) == 2;
    std::fclose(f);
    const long pageSize = sysconf(_SC_PAGE_SIZE);
    return ok && pageSize > 0 ? size_t(resident) * size_t(pageSize) : 0;
}

std::string formatBytes(double bytes) {
    if (bytes >= double(1ull << 40)) return fmt::format("{:.1f} TiB", bytes / double(1ull << 40));
    if (bytes >= double(1ull << 30)) return fmt::format("{:.1f} GiB", bytes / double(1ull << 30));
    if (bytes >= double(1ull << 20)) return fmt::format("{:.1f} MiB", bytes / double(1ull << 20));
    return fmt::format("{:.0f} bytes", bytes);
}

void requireMemory(double bytes, const std::string& what) {
    // A double: products of user-given sizes must not wrap around before they are compared.
    const double have = double(physicalMemoryBytes());
    if (bytes > have)
        throw Error(fmt::format("{} needs {}, more than this machine's {} of memory", what,
                                formatBytes(bytes), formatBytes(have)));
}

}  // namespace viscache
