#pragma once
// The loaded scene: plain data that the Embree wrapper and the integrators consume.

#include <memory>
#include <string>
#include <vector>

#include "viscache/scene/light.h"
#include "viscache/scene/material.h"
#include "viscache/scene/mesh.h"
#include "viscache/scene/pixel_filter.h"
#include "viscache/scene/sampler.h"
#include "viscache/util/error.h"
#include "viscache/util/transform.h"

namespace viscache {

/// Perspective camera as described by the scene file.
struct CameraDesc {
    Transform cameraToWorld;   ///< pbrt camera space: +z forward, +y up, +x right
    float fovDegrees = 90.0f;  ///< field of view of the shorter image axis (pbrt's rule)
};

/// A complete scene: geometry, materials, lights, camera and render settings.
struct Scene {
    std::vector<TriangleMesh> meshes;
    std::vector<std::shared_ptr<const Material>> materials;  ///< TriangleMesh::materialId
    std::vector<std::unique_ptr<Light>> lights;              ///< TriangleMesh::lightId
    CameraDesc camera;
    int width = 640;       ///< Film "image" xresolution
    int height = 480;      ///< Film "image" yresolution
    SourceLocation filmLocation;  ///< the Film directive that set them (empty: defaults)
    int maxDepth = 5;      ///< Integrator "maxdepth" (pbrt's default 5)
    int pixelSamples = 16; ///< Sampler "pixelsamples" (a hint; the CLI sets the real count)
    PixelFilterDesc filter;  ///< PixelFilter (pbrt's default: a box of radius 0.5)
    SamplerDesc sampler;     ///< Sampler (where the scene names none: scrambled Sobol)
    std::string source;    ///< file it was loaded from, or "<builtin:NAME>"

    /// The material `materialId` names, or null for kInvalidId (an interface without a
    /// surface: rays pass straight through).
    const Material* material(uint32_t materialId) const {
        return materialId != kInvalidId ? materials[materialId].get() : nullptr;
    }
    /// Axis-aligned bounds of all mesh vertices (empty scene: both zero).
    void bounds(Vec3& lo, Vec3& hi) const;
    /// Total number of triangles.
    size_t triangleCount() const;
    /// Runs Light::preprocess on every light with the scene bounds. Call once after building.
    void finalize();
};

}  // namespace viscache
