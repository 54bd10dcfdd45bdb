#pragma once
// Shares decoded images between the textures (and lights) that reference the same file.

#include <memory>
#include <string>

#include "viscache/scene/image.h"

namespace viscache {

/// loadImage through a process-wide cache keyed by (path, srgbToLinear); thread-safe. Entries
/// are weak: an image is freed when no texture holds it any more.
std::shared_ptr<const Image> loadImageShared(const std::string& path, bool srgbToLinear,
                                             const SourceLocation& where = {});

}  // namespace viscache
