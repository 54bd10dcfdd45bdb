#pragma once
// Refusing allocations this machine cannot hold, before making them: a film, texture or cache
// sized from user input is checked against physical memory, so an absurd resolution or record
// count ends in one clear message instead of std::bad_alloc or the kernel's OOM killer.

#include <cstddef>
#include <string>

namespace viscache {

/// Bytes of physical memory (sysconf); the largest size_t when it cannot be told.
size_t physicalMemoryBytes();

/// Bytes this process holds in physical memory now (/proc/self/statm); 0 when it cannot be told.
size_t residentBytes();

/// "1.5 GiB", "12.0 MiB", "800 bytes": sizes as the limit messages write them.
std::string formatBytes(double bytes);

/// Throws Error "`what` needs N GiB, more than this machine's M GiB of memory" when `bytes`
/// exceeds physicalMemoryBytes(). `what` should name the input at fault (file:line or option).
void requireMemory(double bytes, const std::string& what);

}  // namespace viscache
