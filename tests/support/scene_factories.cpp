#include "support/scene_factories.h"

#include "viscache/scene/light_factory.h"
#include "viscache/scene/material_factory.h"

namespace viscache::test {

Scene makeFurnaceBox(float albedo, float Le) {
    Scene scene;
    scene.source = "<test:furnace-box>";
    ParamSet params;
    params.add(Param{"rgb", "Kd", {albedo, albedo, albedo}, {}, {}, {}, false});
    scene.materials.push_back(makeMaterial("matte", params, NamedTextures{}, LoadContext{}));

    TriangleMesh box;
    for (int i = 0; i < 8; ++i)
        box.positions.emplace_back(i & 1 ? 1.0f : -1.0f, i & 2 ? 1.0f : -1.0f, i & 4 ? 1.0f : -1.0f);
    const uint32_t faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                  {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (const auto& f : faces)
        for (uint32_t i : {0, 1, 2, 0, 2, 3}) box.indices.push_back(f[i]);
    box.materialId = 0;
    box.emission = Color(Le);
    box.twoSidedEmission = true;
    box.name = "furnace box";
    scene.lights.push_back(makeAreaLight(box));
    box.lightId = 0;
    scene.meshes.push_back(std::move(box));

    scene.camera.cameraToWorld = Transform();  // at the origin, looking along +z
    scene.camera.fovDegrees = 60.0f;
    scene.width = scene.height = 16;
    scene.finalize();
    return scene;
}

TriangleMesh makeBoxMesh(Vec3 lo, Vec3 hi) {
    TriangleMesh box;
    for (int i = 0; i < 8; ++i)
        box.positions.emplace_back(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
    const uint32_t faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                  {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (const auto& f : faces)
        for (uint32_t i : {0, 1, 2, 0, 2, 3}) box.indices.push_back(f[i]);
    return box;
}

Scene makeBoxScene(const std::vector<std::pair<Vec3, Vec3>>& boxes, Vec3 eye, Vec3 target,
                   int emissive) {
    Scene scene;
    scene.source = "<test:boxes>";
    ParamSet params;
    params.add(Param{"rgb", "Kd", {0.5, 0.5, 0.5}, {}, {}, {}, false});
    scene.materials.push_back(makeMaterial("matte", params, NamedTextures{}, LoadContext{}));
    for (const auto& [lo, hi] : boxes) {
        TriangleMesh m = makeBoxMesh(lo, hi);
        m.materialId = 0;
        m.name = "box";
        if (int(scene.meshes.size()) == emissive) {
            m.emission = Color(1.0f);
            m.twoSidedEmission = true;
            scene.lights.push_back(makeAreaLight(m));
            m.lightId = uint32_t(scene.lights.size() - 1);
        }
        scene.meshes.push_back(std::move(m));
    }
    scene.camera.cameraToWorld = Transform::lookAt(eye, target, Vec3(0, 1, 0)).inverse();
    scene.camera.fovDegrees = 60.0f;
    scene.width = 64;
    scene.height = 64;
    scene.finalize();
    return scene;
}

}  // namespace viscache::test
