#pragma once
// `render --camera-path FILE --frames-out PATTERN`: each keyframe's passes rendered into an
// image of its own, named from PATTERN (printf's %d, e.g. frames/f%04d.exr).

#include <string>

namespace viscache::cli {

/// Refuses (UsageError) a pattern without exactly one %d (%04d and the like: digits between
/// % and d) or with any other %, or whose file name does not end in .exr or .png.
void checkFramePattern(const std::string& pattern);
/// The file of frame `frame` (0-based, the keyframe's index) after checkFramePattern.
std::string frameFileName(const std::string& pattern, int frame);

}  // namespace viscache::cli
