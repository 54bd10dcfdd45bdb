#pragma once
// Reading a whole input file (a scene, a mesh, a camera path, a viewer script) as text, with
// the errors every reader of a user's file owes them.

#include <string>

#include "viscache/util/error.h"

namespace viscache {

/// The whole content of `path`, a `kind` of file ("pbrt file", "PLY file", ...). The errors
/// name the place that referenced the file (`referencedFrom`: an Include directive), or the
/// file itself where nothing did (null): MissingFileError where it does not exist or cannot
/// be opened, Error where it is a directory (a stream would read it as empty) or a read
/// fails.
std::string readTextFile(const std::string& path, const std::string& kind,
                         const SourceLocation* referencedFrom = nullptr);

}  // namespace viscache
