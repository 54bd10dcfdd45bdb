#pragma once
// A 64-bit fingerprint of a scene's geometry, stored in saved caches (SPEC 6 "save and
// load") so a cache is refused for a scene its maps were not rendered from.

#include <cstdint>

#include "viscache/scene/scene.h"

namespace viscache {

/// FNV-1a over every mesh's vertex positions and triangle indices (with their counts, so
/// moving a vertex from one mesh to the next changes it too) and the number of materials.
/// Materials' parameters, lights and the camera are left out: they change shading, not the
/// distances a cache stores. Depends only on the values, not on the host's byte order.
uint64_t sceneFingerprint(const Scene& scene);

}  // namespace viscache
