#pragma once
// Fills records' paraboloid maps by casting one ray per disc texel through Embree's stream
// interface (SPEC 3): coherent rays from one origin, in 4x4 texel tiles.

#include <cstdint>
#include <vector>

#include "viscache/accel/embree_scene.h"
#include "viscache/cache/visibility_cache.h"

namespace viscache {

/// Renders maps of one cache against one scene.
class MapRenderer {
public:
    /// Throws Error if the scene has more meshes than a texel can name (65534).
    MapRenderer(const EmbreeScene& accel, VisibilityCache& cache);
    /// A renderer of distance maps in `layout` with no cache behind it (renderDistances
    /// only; `layout` must outlive it).
    MapRenderer(const EmbreeScene& accel, const MapLayout& layout);

    /// Renders the map of record `slot`, in parallel over its texels.
    void render(uint32_t slot) const;
    /// Renders the maps of many records, in parallel over records.
    void renderAll(const std::vector<uint32_t>& slots) const;
    /// Renders distances only (no payload) of a map at p with frame `frame` (z = the normal)
    /// into the padded map `out` (layout().paddedCount() entries; the caller fills the ones
    /// outside the disc with kNoDistanceBits once), on the calling thread: instant
    /// radiosity's per-VPL shadow maps, in the same layout as the records' distance copies
    /// so one lookup serves both.
    void renderDistances(Vec3 p, const Frame& frame, TexelDistance* out) const;
    /// Offset of map ray origins along the record normal.
    float originOffset() const { return m_offset; }
    /// The offset a renderer over `accel` uses (a few times the scene's ray epsilon).
    static float originOffsetFor(const EmbreeScene& accel) { return 4.0f * accel.epsilon(); }

private:
    void renderRange(uint32_t slot, size_t begin, size_t end) const;
    /// Texels [begin, end) of the render order of a map at p (frame z = normal): whole texels,
    /// or where `texels` is null distances only.
    void renderRange(Vec3 p, const Frame& frame, Texel* texels, TexelDistance* distances,
                     size_t begin, size_t end) const;

    const EmbreeScene& m_accel;
    VisibilityCache* m_cache;  // null: renderDistances only
    std::vector<uint32_t> m_order;       // packed texel indices in render order
    std::vector<uint32_t> m_paddedOrder;  // their entries in a padded distance map
    std::vector<Vec3> m_localDirections;  // per entry of m_order
    float m_offset;
};

}  // namespace viscache
