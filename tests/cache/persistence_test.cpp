#include "viscache/cache/persistence.h"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "support/temp_files.h"
#include "viscache/accel/embree_scene.h"
#include "viscache/cache/map_layout.h"
#include "viscache/cache/query.h"
#include "viscache/cache/refinement.h"
#include "viscache/cache/scene_fingerprint.h"
#include "viscache/scene/default_scenes.h"
#include "viscache/util/error.h"
#include "viscache/util/fnv1a.h"
#include "viscache/util/rng.h"

namespace viscache {
namespace {

// File layout constants the damage tests aim at (docs/cache_file_format.md).
constexpr size_t kHeaderBytes = 72;
constexpr size_t kEntryBytes = 64;

std::vector<char> readBytes(const std::filesystem::path& path) {
    std::ifstream f(path, std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

void writeBytes(const std::filesystem::path& path, const std::vector<char>& bytes) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(bytes.data(), std::streamsize(bytes.size()));
}

/// The message of the Error `f` throws ("" if it throws none, which fails the test).
template <typename F>
std::string errorOf(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    ADD_FAILURE() << "no Error thrown";
    return "";
}

/// One small cache of the Cornell box shared by the suite: built with holes in its slots
/// (records removed after the build) and utility gathered, so every saved field and the
/// slot bookkeeping of loading are exercised.
class Persistence : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        s_scene = std::make_unique<Scene>(makeCornellBox());
        s_accel = std::make_unique<EmbreeScene>(*s_scene);
        s_camera = std::make_unique<PerspectiveCamera>(s_scene->camera, 64, 64);
        CacheConfig config;
        config.capacity = 200;
        config.mapResolution = 32;
        config.alpha = 0.4f;
        s_cache = std::make_unique<VisibilityCache>(config);
        CacheRefiner refiner(*s_accel, *s_cache, 7);
        refiner.build(*s_camera, 150);
        for (uint32_t slot : {0u, 3u, 10u, 57u})
            if (s_cache->alive(slot)) s_cache->removeRecord(slot);
        refiner.relinkAll();
        gatherCameraUtility(*s_accel, *s_camera, *s_cache, 2048, 1, 3, 11);
        updateImportance(*s_cache);
    }
    static void TearDownTestSuite() {
        s_cache.reset();
        s_camera.reset();
        s_accel.reset();
        s_scene.reset();
    }

    void SetUp() override {
        m_dir = test::freshTempDirForCurrentTest();
        m_file = (m_dir / "cornell.vcache").string();
        saveCache(*s_cache, *s_scene, m_file);
    }

    /// Bytes of one record's section in the saved file.
    static size_t sectionBytes() { return kEntryBytes + s_cache->layout().texelCount() * sizeof(Texel) + 8; }

    static std::unique_ptr<Scene> s_scene;
    static std::unique_ptr<EmbreeScene> s_accel;
    static std::unique_ptr<PerspectiveCamera> s_camera;
    static std::unique_ptr<VisibilityCache> s_cache;
    std::filesystem::path m_dir;
    std::string m_file;
};

std::unique_ptr<Scene> Persistence::s_scene;
std::unique_ptr<EmbreeScene> Persistence::s_accel;
std::unique_ptr<PerspectiveCamera> Persistence::s_camera;
std::unique_ptr<VisibilityCache> Persistence::s_cache;

TEST_F(Persistence, LoadedCacheHoldsEveryRecordFieldAndTexel) {
    const VisibilityCache& a = *s_cache;
    ASSERT_GT(a.size(), 100u);
    ASSERT_FALSE(a.alive(3));  // the holes the suite made are part of what is checked
    std::unique_ptr<VisibilityCache> b = loadCache(m_file, *s_scene);
    EXPECT_EQ(b->size(), a.size());
    EXPECT_EQ(b->capacity(), a.capacity());
    EXPECT_EQ(b->config().mapResolution, a.config().mapResolution);
    EXPECT_EQ(b->config().alpha, a.config().alpha);
    EXPECT_EQ(b->config().correlationDirections, a.config().correlationDirections);
    EXPECT_EQ(b->config().neighbourCandidates, a.config().neighbourCandidates);
    EXPECT_EQ(b->scale(), a.scale());
    ASSERT_EQ(b->liveSlots(), a.liveSlots());
    const uint32_t texels = a.layout().texelCount();
    int linked = 0;
    for (uint32_t s : a.liveSlots()) {
        const Record& ra = a.record(s);
        const Record& rb = b->record(s);
        EXPECT_EQ(rb.p.x, ra.p.x);
        EXPECT_EQ(rb.p.y, ra.p.y);
        EXPECT_EQ(rb.p.z, ra.p.z);
        EXPECT_EQ(rb.n.x, ra.n.x);
        EXPECT_EQ(rb.n.y, ra.n.y);
        EXPECT_EQ(rb.n.z, ra.n.z);
        EXPECT_EQ(rb.frame.t.x, ra.frame.t.x);
        EXPECT_EQ(rb.neighbours, ra.neighbours) << "slot " << s;
        EXPECT_EQ(rb.rho, ra.rho);
        EXPECT_EQ(rb.gamma, ra.gamma);
        EXPECT_EQ(rb.serial, ra.serial);
        EXPECT_EQ(b->utility(s), a.utility(s));
        for (uint32_t n : rb.neighbours) linked += n != kInvalidId;
        ASSERT_EQ(std::memcmp(b->texels(s), a.texels(s), texels * sizeof(Texel)), 0)
            << "map of slot " << s;
        // The distance copy visibility queries read follows the texels, in both caches (a:
        // rendered by refinement, b: loaded).
        for (uint32_t t = 0; t < texels; ++t) {
            const uint32_t e = a.layout().paddedOf(t);
            ASSERT_EQ(a.distanceMap(s).base[e].bits(), a.texels(s)[t].distance.bits());
            ASSERT_EQ(b->distanceMap(s).base[e].bits(), b->texels(s)[t].distance.bits());
        }
    }
    EXPECT_GT(linked, int(a.size()));  // links exist, so their equality means something
}

TEST_F(Persistence, InMemoryBytesAreTheFileAndLoadAsIt) {
    // MPI ranks send the cache as these bytes: they must be the file's, byte for byte, and
    // read back with the file's checks.
    const LargeArray<char> sent = cacheToBytes(*s_cache, *s_scene);
    const std::vector<char> bytes(sent.data(), sent.data() + sent.size());
    EXPECT_EQ(bytes, readBytes(m_file));
    std::unique_ptr<VisibilityCache> b =
        cacheFromBytes(bytes.data(), bytes.size(), "sent bytes", *s_scene);
    ASSERT_EQ(b->liveSlots(), s_cache->liveSlots());
    const uint32_t texels = s_cache->layout().texelCount();
    for (uint32_t s : s_cache->liveSlots()) {
        EXPECT_EQ(b->record(s).neighbours, s_cache->record(s).neighbours);
        ASSERT_EQ(std::memcmp(b->texels(s), s_cache->texels(s), texels * sizeof(Texel)), 0);
    }
    // A damaged copy is refused under the name it was given.
    std::vector<char> damaged = bytes;
    damaged[kHeaderBytes + kEntryBytes + 5] ^= 0x40;
    const std::string message = errorOf(
        [&] { cacheFromBytes(damaged.data(), damaged.size(), "sent bytes", *s_scene); });
    EXPECT_NE(message.find("sent bytes: corrupt cache file"), std::string::npos) << message;
    std::vector<char> cut(bytes.begin(), bytes.end() - 100);
    EXPECT_NE(errorOf([&] { cacheFromBytes(cut.data(), cut.size(), "sent bytes", *s_scene); })
                  .find("truncated"),
              std::string::npos);
}

TEST_F(Persistence, LoadedCacheAnswersVisibilityQueriesIdentically) {
    std::unique_ptr<VisibilityCache> loaded = loadCache(m_file, *s_scene);
    // Surface points the camera sees: where the cache has records to answer from.
    Rng rng(5);
    std::vector<SurfaceHit> hits;
    while (hits.size() < 2000) {
        Ray ray = s_camera->generateRay(rng.nextFloat() * 64.0f, rng.nextFloat() * 64.0f);
        SurfaceHit hit;
        if (s_accel->intersect(ray, &hit)) {
            hit.ng = faceForward(hit.ng, -ray.dir);
            hits.push_back(hit);
        }
    }
    int answered = 0;
    for (int i = 0; i < 1000; ++i) {
        const SurfaceHit& a = hits[size_t(2 * i)];
        const SurfaceHit& b = hits[size_t(2 * i + 1)];
        CachedVisibility va = cachedVisibility(*s_cache, a.p, a.ng, b.p);
        CachedVisibility vb = cachedVisibility(*loaded, a.p, a.ng, b.p);
        ASSERT_EQ(vb.visibility, va.visibility) << "pair " << i;
        ASSERT_EQ(vb.records, va.records) << "pair " << i;
        answered += va.records > 0;
    }
    EXPECT_GT(answered, 500);  // most queries were answered by records, not skipped
}

TEST_F(Persistence, SummaryReadsTheStatisticsWithoutAScene) {
    CacheFileSummary s = readCacheSummary(m_file);
    EXPECT_EQ(s.version, kCacheFileVersion);
    EXPECT_EQ(s.sceneFingerprint, sceneFingerprint(*s_scene));
    EXPECT_EQ(s.records(), s_cache->size());
    EXPECT_EQ(s.config.capacity, 200u);
    EXPECT_EQ(s.config.mapResolution, 32);
    EXPECT_EQ(s.fileBytes, std::filesystem::file_size(m_file));
    EXPECT_EQ(s.fileBytes, kHeaderBytes + s_cache->size() * sectionBytes());
    EXPECT_EQ(s.memoryBytes, s_cache->bytes());
    std::vector<uint32_t> slots = s_cache->liveSlots();
    ASSERT_EQ(s.rho.size(), slots.size());
    for (size_t i = 0; i < slots.size(); ++i) {
        EXPECT_EQ(s.rho[i], s_cache->record(slots[i]).rho);
        EXPECT_EQ(s.gamma[i], s_cache->record(slots[i]).gamma);
        EXPECT_EQ(s.utility[i], s_cache->utility(slots[i]));
    }
}

TEST_F(Persistence, SavingReplacesTheFileAndLeavesNothingBesideIt) {
    saveCache(*s_cache, *s_scene, m_file);
    size_t files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(m_dir)) {
        ++files;
        EXPECT_EQ(entry.path().filename(), "cornell.vcache");
    }
    EXPECT_EQ(files, 1u);
    EXPECT_NO_THROW(loadCache(m_file, *s_scene));
}

TEST_F(Persistence, RefusesACacheBuiltForAnotherScene) {
    Scene moved = makeCornellBox();
    moved.meshes[0].positions[0].x += 0.01f;
    std::string message = errorOf([&] { loadCache(m_file, moved); });
    EXPECT_NE(message.find("another scene"), std::string::npos) << message;
    EXPECT_NE(message.find(m_file), std::string::npos) << message;
}

TEST_F(Persistence, RefusesTruncatedFilesAtEveryKindOfCut) {
    const std::vector<char> bytes = readBytes(m_file);
    const size_t section = sectionBytes();
    const std::filesystem::path cut = m_dir / "cut.vcache";
    for (size_t length : {size_t(0), size_t(5), size_t(8), size_t(10), size_t(40),
                          kHeaderBytes - 1, kHeaderBytes, kHeaderBytes + 30,
                          kHeaderBytes + kEntryBytes + 100,             // in the first map
                          kHeaderBytes + 3 * section + kEntryBytes + 1500,  // in a payload
                          bytes.size() - 8, bytes.size() - 1}) {
        ASSERT_LT(length, bytes.size());
        writeBytes(cut, std::vector<char>(bytes.begin(), bytes.begin() + std::ptrdiff_t(length)));
        std::string message = errorOf([&] { loadCache(cut.string(), *s_scene); });
        EXPECT_NE(message.find(cut.string()), std::string::npos) << message;
        if (length >= 12) {
            EXPECT_NE(message.find("truncated"), std::string::npos) << length << ": " << message;
        }
        errorOf([&] { readCacheSummary(cut.string()); });
    }
}

TEST_F(Persistence, RefusesAFlippedByteAsCorrupt) {
    const std::vector<char> original = readBytes(m_file);
    const size_t section = sectionBytes();
    const size_t texels = s_cache->layout().texelCount();
    const std::filesystem::path bad = m_dir / "bad.vcache";
    for (size_t offset : {size_t(20),                                         // fingerprint
                          size_t(28),                                         // capacity
                          kHeaderBytes + 5 * section + 4,                     // a position
                          kHeaderBytes + 5 * section + kEntryBytes + 301,     // a distance
                          kHeaderBytes + 9 * section + kEntryBytes + 2 * texels + 77,  // payload
                          original.size() - 3}) {                             // a checksum
        std::vector<char> bytes = original;
        bytes[offset] = char(bytes[offset] ^ 0x10);
        writeBytes(bad, bytes);
        std::string message = errorOf([&] { loadCache(bad.string(), *s_scene); });
        EXPECT_NE(message.find("corrupt"), std::string::npos) << offset << ": " << message;
        message = errorOf([&] { readCacheSummary(bad.string()); });
        EXPECT_NE(message.find("corrupt"), std::string::npos) << offset << ": " << message;
    }
    // Sections are verified in batches on every core; the error names the first damaged
    // record in the file, whichever the threads found first.
    const size_t records = (original.size() - kHeaderBytes) / section;
    ASSERT_GE(records, 10u);
    std::vector<char> twice = original;
    for (size_t record : {size_t(9), size_t(2), records - 1})
        twice[kHeaderBytes + record * section + kEntryBytes + 301] ^= 0x10;
    writeBytes(bad, twice);
    const std::string expected =
        fmt::format("checksum mismatch in record 3 of {}", records);
    for (int round = 0; round < 4; ++round) {
        EXPECT_NE(errorOf([&] { loadCache(bad.string(), *s_scene); }).find(expected),
                  std::string::npos);
        EXPECT_NE(errorOf([&] { readCacheSummary(bad.string()); }).find(expected),
                  std::string::npos);
    }
}

TEST_F(Persistence, RefusesOtherFilesAndVersionsAndTrailingBytes) {
    std::vector<char> bytes = readBytes(m_file);
    const std::filesystem::path other = m_dir / "other.vcache";

    std::vector<char> magic = bytes;
    magic[0] = 'X';
    writeBytes(other, magic);
    std::string message = errorOf([&] { loadCache(other.string(), *s_scene); });
    EXPECT_NE(message.find("not a viscache cache file"), std::string::npos) << message;

    std::vector<char> version = bytes;
    // A version this build does not read (the next one; older ones are refused the same way).
    version[8] = char(kCacheFileVersion + 1);
    writeBytes(other, version);
    message = errorOf([&] { readCacheSummary(other.string()); });
    EXPECT_NE(message.find("version " + std::to_string(kCacheFileVersion + 1)), std::string::npos)
        << message;

    std::vector<char> longer = bytes;
    longer.push_back(0);
    writeBytes(other, longer);
    message = errorOf([&] { loadCache(other.string(), *s_scene); });
    EXPECT_NE(message.find("corrupt"), std::string::npos) << message;

    message = errorOf([&] { loadCache((m_dir / "absent.vcache").string(), *s_scene); });
    EXPECT_NE(message.find("absent.vcache"), std::string::npos) << message;
}

// Found by fuzz/fuzz_cache_file: a header naming a large resolution with a texel count that
// does not match it (and a valid checksum) took seconds to refuse, as the layout of that
// resolution was built twice for the check. Now its texels are counted; the cost is not
// timed here (tests never assert a time), this keeps the check and its message right.
TEST_F(Persistence, RefusesATexelCountThatDoesNotMatchALargeResolution) {
    using ::testing::HasSubstr;
    std::vector<char> bytes = readBytes(m_file);
    const int32_t resolution = 4096;
    std::memcpy(bytes.data() + 24, &resolution, 4);  // little-endian host, as the format
    const uint64_t checksum = fnv1a(bytes.data(), kHeaderBytes - 8);
    std::memcpy(bytes.data() + kHeaderBytes - 8, &checksum, 8);
    const std::filesystem::path bad = m_dir / "resolution.vcache";
    writeBytes(bad, bytes);
    const std::string expected =
        fmt::format("corrupt cache file ({} texels per map, but resolution 4096 stores {})",
                    s_cache->layout().texelCount(), MapLayout::texelCountFor(4096));
    EXPECT_THAT(errorOf([&] { readCacheSummary(bad.string()); }), HasSubstr(expected));
    EXPECT_THAT(errorOf([&] { loadCache(bad.string(), *s_scene); }), HasSubstr(expected));
}

TEST(SceneFingerprint, ChangesWithGeometryAndMaterialCountOnly) {
    Scene a = makeCornellBox(), b = makeCornellBox();
    const uint64_t base = sceneFingerprint(a);
    EXPECT_EQ(sceneFingerprint(b), base);

    b.meshes[1].positions[2].y += 1e-4f;
    EXPECT_NE(sceneFingerprint(b), base);

    Scene c = makeCornellBox();
    std::swap(c.meshes[0].indices[0], c.meshes[0].indices[1]);
    EXPECT_NE(sceneFingerprint(c), base);

    Scene d = makeCornellBox();
    d.materials.push_back(d.materials[0]);
    EXPECT_NE(sceneFingerprint(d), base);

    // A vertex moved from the end of one mesh to the start of the next keeps the same
    // concatenated positions: the per-mesh counts still tell them apart.
    Scene e = makeCornellBox();
    ASSERT_GE(e.meshes.size(), 2u);
    e.meshes[1].positions.insert(e.meshes[1].positions.begin(), e.meshes[0].positions.back());
    e.meshes[0].positions.pop_back();
    EXPECT_NE(sceneFingerprint(e), base);

    // The camera changes what is rendered, not what a cache stores.
    Scene f = makeCornellBox();
    f.width = 17;
    EXPECT_EQ(sceneFingerprint(f), base);
}

}  // namespace
}  // namespace viscache
