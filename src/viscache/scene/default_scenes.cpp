#include "viscache/scene/default_scenes.h"

#include <cmath>

#include "viscache/scene/light_factory.h"
#include "viscache/scene/material_factory.h"

namespace viscache {

namespace {

// Published vertex data in millimetres; each quad is four corners in order.
struct Quad {
    float v[4][3];
};

const Quad kFloor = {{{552.8f, 0, 0}, {0, 0, 0}, {0, 0, 559.2f}, {549.6f, 0, 559.2f}}};
const Quad kCeiling = {{{556, 548.8f, 0}, {556, 548.8f, 559.2f}, {0, 548.8f, 559.2f}, {0, 548.8f, 0}}};
const Quad kBackWall = {{{549.6f, 0, 559.2f}, {0, 0, 559.2f}, {0, 548.8f, 559.2f}, {556, 548.8f, 559.2f}}};
const Quad kRightWall = {{{0, 0, 559.2f}, {0, 0, 0}, {0, 548.8f, 0}, {0, 548.8f, 559.2f}}};  // green
const Quad kLeftWall = {{{552.8f, 0, 0}, {549.6f, 0, 559.2f}, {556, 548.8f, 559.2f}, {556, 548.8f, 0}}};  // red
// The light hangs 0.1 mm under the ceiling so the two never coincide.
const Quad kLight = {{{343, 548.7f, 227}, {343, 548.7f, 332}, {213, 548.7f, 332}, {213, 548.7f, 227}}};
const Quad kShortBlock[5] = {
    {{{130, 165, 65}, {82, 165, 225}, {240, 165, 272}, {290, 165, 114}}},
    {{{290, 0, 114}, {290, 165, 114}, {240, 165, 272}, {240, 0, 272}}},
    {{{130, 0, 65}, {130, 165, 65}, {290, 165, 114}, {290, 0, 114}}},
    {{{82, 0, 225}, {82, 165, 225}, {130, 165, 65}, {130, 0, 65}}},
    {{{240, 0, 272}, {240, 165, 272}, {82, 165, 225}, {82, 0, 225}}},
};
const Quad kTallBlock[5] = {
    {{{423, 330, 247}, {265, 330, 296}, {314, 330, 456}, {472, 330, 406}}},
    {{{423, 0, 247}, {423, 330, 247}, {472, 330, 406}, {472, 0, 406}}},
    {{{472, 0, 406}, {472, 330, 406}, {314, 330, 456}, {314, 0, 456}}},
    {{{314, 0, 456}, {314, 330, 456}, {265, 330, 296}, {265, 0, 296}}},
    {{{265, 0, 296}, {265, 330, 296}, {423, 330, 247}, {423, 0, 247}}},
};

constexpr float kMillimetre = 0.001f;

void addQuad(TriangleMesh& mesh, const Quad& q) {
    uint32_t base = uint32_t(mesh.positions.size());
    for (const auto& v : q.v) mesh.positions.emplace_back(v[0] * kMillimetre, v[1] * kMillimetre,
                                                          v[2] * kMillimetre);
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) mesh.indices.push_back(base + i);
}

uint32_t addMatte(Scene& scene, Color kd) {
    ParamSet params;
    params.add(Param{"rgb", "Kd", {kd.r, kd.g, kd.b}, {}, {}, {}, false});
    scene.materials.push_back(makeMaterial("matte", params, NamedTextures{}, LoadContext{}));
    return uint32_t(scene.materials.size() - 1);
}

TriangleMesh meshOf(std::initializer_list<const Quad*> quads, uint32_t material,
                    const char* name) {
    TriangleMesh mesh;
    for (const Quad* q : quads) addQuad(mesh, *q);
    mesh.materialId = material;
    mesh.name = name;
    return mesh;
}

}  // namespace

Scene makeCornellBox() {
    Scene scene;
    scene.source = "<builtin:cornell-box>";
    // Reflectances as in the widely used RGB versions of the measured spectra.
    uint32_t white = addMatte(scene, Color(0.725f, 0.71f, 0.68f));
    uint32_t red = addMatte(scene, Color(0.63f, 0.065f, 0.05f));
    uint32_t green = addMatte(scene, Color(0.14f, 0.45f, 0.091f));
    uint32_t black = addMatte(scene, Color(0.0f));

    scene.meshes.push_back(meshOf({&kFloor, &kCeiling, &kBackWall}, white, "cornell:white"));
    scene.meshes.push_back(meshOf({&kLeftWall}, red, "cornell:left(red)"));
    scene.meshes.push_back(meshOf({&kRightWall}, green, "cornell:right(green)"));
    scene.meshes.push_back(meshOf({&kShortBlock[0], &kShortBlock[1], &kShortBlock[2],
                                   &kShortBlock[3], &kShortBlock[4]},
                                  white, "cornell:short block"));
    scene.meshes.push_back(meshOf({&kTallBlock[0], &kTallBlock[1], &kTallBlock[2],
                                   &kTallBlock[3], &kTallBlock[4]},
                                  white, "cornell:tall block"));

    // Which side of each published quad faces the room depends on its winding; surfaces are
    // two-sided for shading, but the light emits on one side only: make it face down.
    TriangleMesh light = meshOf({&kLight}, black, "cornell:light");
    Vec3 n = cross(light.positions[1] - light.positions[0], light.positions[2] - light.positions[0]);
    light.flipNormals = n.y > 0;
    light.emission = Color(17.0f, 12.0f, 4.0f);
    scene.lights.push_back(makeAreaLight(light));
    light.lightId = uint32_t(scene.lights.size() - 1);
    scene.meshes.push_back(std::move(light));

    // Camera at (278, 273, -800) mm looking along +z; world x grows to the viewer's left in
    // the published data (the red wall at x = 556 is on the left), while pbrt's camera space
    // has +x to the right: mirror x in the camera-to-world transform.
    Matrix4 m = Matrix4::identity();
    m.m[0][0] = -1.0;
    m.m[0][3] = 278.0 * kMillimetre;
    m.m[1][3] = 273.0 * kMillimetre;
    m.m[2][3] = -800.0 * kMillimetre;
    scene.camera.cameraToWorld = Transform(m);
    scene.camera.fovDegrees = float(2.0 * std::atan(12.5 / 35.0) * 180.0 / 3.14159265358979323846);
    scene.width = 512;
    scene.height = 512;
    scene.maxDepth = 16;
    scene.finalize();
    return scene;
}

}  // namespace viscache
