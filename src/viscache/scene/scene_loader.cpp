#include "viscache/scene/scene_loader.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "viscache/scene/mesh_import.h"
#include "viscache/scene/parser.h"
#include "viscache/scene/scene_builder.h"

namespace viscache {

Scene loadScene(const std::string& path, const LoadOptions& options) {
    if (!std::filesystem::exists(path)) throw MissingFileError(SourceLocation{path, 0, 0}, path);
    if (std::filesystem::is_directory(path))
        throw Error(path + ": is a directory, not a scene file");
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (ext != ".pbrt") {
        Scene scene = importMesh(path, options);
        scene.finalize();
        return scene;
    }
    SceneBuilder builder(options);
    parseFile(path, builder);
    Scene scene = builder.finish();
    scene.source = path;
    return scene;
}

Scene loadPbrtString(const std::string& text, const std::string& name, const std::string& directory,
                     const LoadOptions& options) {
    SceneBuilder builder(options);
    parseString(text, name, directory, builder);
    Scene scene = builder.finish();
    scene.source = name;
    return scene;
}

}  // namespace viscache
