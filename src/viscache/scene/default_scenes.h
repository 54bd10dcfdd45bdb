#pragma once
// Scenes built in code, so `viscache render` works without any file.

#include "viscache/scene/scene.h"

namespace viscache {

/// The Cornell box from the published measurements (Cornell University Program of Computer
/// Graphics, "Cornell Box Data"), in metres, with its camera: 35 mm focal length on a 25 mm
/// film (fov 39.3 degrees), a 130 x 105 mm light under the ceiling, matte surfaces.
Scene makeCornellBox();

}  // namespace viscache
