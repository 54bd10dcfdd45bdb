#include "viscache/cache/persistence.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "viscache/cache/scene_fingerprint.h"
#include "viscache/util/error.h"
#include "viscache/util/fnv1a.h"
#include "viscache/util/memory.h"

namespace viscache {

namespace {

// File layout (docs/cache_file_format.md): a fixed header, then one section per live record
// in ascending slot order, each ending with its own checksum so damage is reported where it is.
constexpr char kMagic[8] = {'V', 'I', 'S', 'C', 'A', 'C', 'H', 'E'};
constexpr uint32_t kHeaderBytes = 72;       // including its trailing checksum
constexpr uint32_t kEntryBytes = 64;        // a record's fields, before its maps
constexpr uint32_t kChecksumBytes = 8;
// Sections are encoded or verified on every core a batch at a time, while the file is
// written or read in order: 64 of them (13 MB at the default resolution), fewer where they
// are large, so that the batch stays within 32 MB unless one section alone is larger.
constexpr uint32_t kSectionBatch = 64;
constexpr uint64_t kSectionBatchBytes = uint64_t(32) << 20;
constexpr uint32_t kTexelBytes = sizeof(Texel);
static_assert(kTexelBytes == 16);

// Bounds on configuration fields that are not backed by the file's size: beyond them a
// writer was broken, and honouring them would mean absurd allocations.
constexpr int kMaxCorrelationDirections = 1 << 20;
constexpr int kMaxNeighbourCandidates = 1 << 16;

/// Little-endian encoding of scalars into a byte buffer.
class ByteWriter {
public:
    void u32(uint32_t v) {
        for (int i = 0; i < 4; ++i) m_bytes.push_back(static_cast<unsigned char>(v >> (8 * i)));
    }
    void u64(uint64_t v) {
        u32(uint32_t(v));
        u32(uint32_t(v >> 32));
    }
    void i32(int32_t v) { u32(std::bit_cast<uint32_t>(v)); }
    void f32(float v) { u32(std::bit_cast<uint32_t>(v)); }
    void bytes(const void* data, size_t n) {
        const auto* b = static_cast<const unsigned char*>(data);
        m_bytes.insert(m_bytes.end(), b, b + n);
    }
    std::vector<unsigned char>& data() { return m_bytes; }

private:
    std::vector<unsigned char> m_bytes;
};

/// Little-endian decoding from a byte buffer whose size the caller has checked.
class ByteReader {
public:
    explicit ByteReader(const unsigned char* data) : m_p(data) {}
    uint32_t u32() {
        uint32_t v = uint32_t(m_p[0]) | uint32_t(m_p[1]) << 8 | uint32_t(m_p[2]) << 16 |
                     uint32_t(m_p[3]) << 24;
        m_p += 4;
        return v;
    }
    uint64_t u64() {
        uint64_t lo = u32();
        return lo | uint64_t(u32()) << 32;
    }
    int32_t i32() { return std::bit_cast<int32_t>(u32()); }
    float f32() { return std::bit_cast<float>(u32()); }

private:
    const unsigned char* m_p;
};

/// Texel arrays are sequences of 16-bit values (half distances; the payload's six uint16
/// and half fields): on a little-endian host they are the file's bytes as they are.
void toLittleEndianTexels(unsigned char* data, size_t texels) {
    // A texel is four 16-bit fields (distance, mesh, normal[2]) and two 32-bit ones (u, v).
    if constexpr (std::endian::native == std::endian::big) {
        for (size_t i = 0; i < texels; ++i, data += kTexelBytes) {
            for (int k = 0; k < 8; k += 2) std::swap(data[k], data[k + 1]);
            for (int k = 8; k < 16; k += 4) {
                std::swap(data[k], data[k + 3]);
                std::swap(data[k + 1], data[k + 2]);
            }
        }
    } else {
        (void)data, (void)texels;
    }
}

/// The header's fields (the layout's first 64 bytes).
struct Header {
    uint32_t version = 0;
    uint64_t fingerprint = 0;
    CacheConfig config;
    float scale = 0.0f;
    uint32_t records = 0;
    uint32_t texels = 0;
    uint32_t entryBytes = 0;
};

/// One record's fields as stored.
struct Entry {
    uint32_t slot = 0;
    Vec3 p, n;
    std::array<uint32_t, kNeighbourCount> neighbours{};
    float rho = 0, gamma = 0, utility = 0;
    uint32_t serial = 0;
    uint32_t flags = 0;
};

uint64_t sectionBytes(uint32_t texels) {
    return uint64_t(kEntryBytes) + uint64_t(texels) * kTexelBytes + kChecksumBytes;
}

uint32_t sectionsPerBatch(uint32_t texels) {
    return uint32_t(std::clamp<uint64_t>(kSectionBatchBytes / sectionBytes(texels), 1,
                                         kSectionBatch));
}

bool finite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// A cache file's bytes held in memory, read as a stream.
class ByteView : public std::streambuf {
public:
    ByteView(const char* data, size_t size) {
        char* p = const_cast<char*>(data);  // only ever read
        setg(p, p, p + size);
    }
};

/// Reads a cache file section by section, verifying each checksum before anything of the
/// section is used. Every size is checked against the file's size before it is read or
/// allocated, so a damaged file ends in an Error, never in a read out of bounds.
class CacheFileReader {
public:
    explicit CacheFileReader(const std::string& path) : m_path(path), m_in(&m_file) {
        std::error_code ec;
        m_fileBytes = std::filesystem::file_size(path, ec);
        if (ec) throw Error(path + ": cannot open the cache file (" + ec.message() + ")");
        m_file.open(path, std::ios::binary);
        if (!m_file) throw Error(path + ": cannot open the cache file");
        readHeader();
    }
    /// The `size` bytes of `in` (`name` names them in errors), as if they were a file.
    CacheFileReader(const std::string& name, std::istream& in, uint64_t size)
        : m_path(name), m_in(&in), m_fileBytes(size) {
        readHeader();
    }

    const Header& header() const { return m_header; }
    uint64_t fileBytes() const { return m_fileBytes; }
    /// The file's path, or the name its bytes were given.
    const std::string& name() const { return m_path; }

    /// Reads the next min(sectionsPerBatch, records left) record sections into the reader's
    /// buffer (overwriting the last batch) and verifies their checksums; returns how many.
    /// section(k) then gives their fields, in order.
    uint32_t readBatch() {
        const uint32_t count =
            std::min(sectionsPerBatch(m_header.texels),
                     m_header.records - m_batchFirst - m_batchCount);
        m_batchFirst += m_batchCount;
        m_batchCount = count;
        const size_t bytes = sectionBytes(m_header.texels);
        m_sections.resize(size_t(count) * bytes);
        read(m_sections.data(), m_sections.size(), "record sections");
        m_intact.assign(count, 0);
        tbb::parallel_for(uint32_t(0), count, [&](uint32_t k) {
            const unsigned char* s = sectionData(k);
            ByteReader tail(s + bytes - kChecksumBytes);
            m_intact[k] = fnv1a(s, bytes - kChecksumBytes) == tail.u64();
        });
        return count;
    }

    /// The fields of section k of the last batch (k ascending from 0: records are checked in
    /// the file's order, so the first damaged one is the one reported).
    Entry section(uint32_t k) {
        const uint32_t index = m_batchFirst + k;
        if (!m_intact[k])
            throw corrupt(fmt::format("checksum mismatch in record {} of {}", index + 1,
                                      m_header.records));
        ByteReader r(sectionData(k));
        Entry e;
        e.slot = r.u32();
        for (Vec3* v : {&e.p, &e.n}) {
            float x = r.f32(), y = r.f32(), z = r.f32();
            *v = Vec3(x, y, z);
        }
        for (uint32_t& s : e.neighbours) s = r.u32();
        e.rho = r.f32();
        e.gamma = r.f32();
        e.utility = r.f32();
        e.serial = r.u32();
        e.flags = r.u32();
        validate(e, index);
        m_lastSlot = e.slot;
        return e;
    }

    /// The map of section k of the last batch (texels() * 16 bytes, little-endian).
    const unsigned char* texelBytes(uint32_t k) const { return sectionData(k) + kEntryBytes; }

    Error corrupt(const std::string& what) const {
        return Error(m_path + ": corrupt cache file (" + what + ")");
    }

private:
    const unsigned char* sectionData(uint32_t k) const {
        return m_sections.data() + size_t(k) * sectionBytes(m_header.texels);
    }

    void read(unsigned char* data, size_t bytes, const char* what) {
        // The total size was checked against the header, so a short read means the file
        // changed under us or the disk failed.
        if (!m_in->read(reinterpret_cast<char*>(data), std::streamsize(bytes)))
            throw Error(m_path + ": cannot read the cache file's " + what);
    }

    void readHeader() {
        if (m_fileBytes < sizeof(kMagic))
            throw Error(fmt::format("{}: not a viscache cache file (only {} bytes)", m_path,
                                    m_fileBytes));
        unsigned char buf[kHeaderBytes];
        read(buf, sizeof(kMagic), "header");
        if (std::memcmp(buf, kMagic, sizeof(kMagic)) != 0)
            throw Error(m_path + ": not a viscache cache file (no VISCACHE signature)");
        if (m_fileBytes < 12)
            throw Error(fmt::format("{}: truncated cache file ({} bytes)", m_path, m_fileBytes));
        read(buf + 8, 4, "header");
        ByteReader r(buf + 8);
        m_header.version = r.u32();
        if (m_header.version != kCacheFileVersion)
            throw Error(fmt::format(
                "{}: cache file format version {}, but this viscache reads version {} "
                "(rebuild the cache with `viscache cache build`)",
                m_path, m_header.version, kCacheFileVersion));
        if (m_fileBytes < kHeaderBytes)
            throw Error(fmt::format("{}: truncated cache file ({} bytes, shorter than its {}-byte "
                                    "header)",
                                    m_path, m_fileBytes, kHeaderBytes));
        read(buf + 12, kHeaderBytes - 12, "header");
        ByteReader h(buf + 12);
        const uint32_t headerBytes = h.u32();
        m_header.fingerprint = h.u64();
        CacheConfig& c = m_header.config;
        c.mapResolution = h.i32();
        c.capacity = h.u32();
        c.alpha = h.f32();
        c.correlationDirections = h.i32();
        c.neighbourCandidates = h.i32();
        m_header.scale = h.f32();
        m_header.records = h.u32();
        m_header.texels = h.u32();
        m_header.entryBytes = h.u32();
        (void)h.u32();  // reserved
        if (fnv1a(buf, kHeaderBytes - kChecksumBytes) != h.u64())
            throw corrupt("header checksum mismatch");
        // A valid checksum over invalid values means a broken writer: refuse them the same way.
        if (headerBytes != kHeaderBytes || m_header.entryBytes != kEntryBytes)
            throw corrupt(fmt::format("header of {} bytes with {}-byte records, expected {} and {}",
                                      headerBytes, m_header.entryBytes, kHeaderBytes, kEntryBytes));
        if (c.mapResolution < 2 || c.mapResolution > 4096)
            throw corrupt(fmt::format("map resolution {}", c.mapResolution));
        if (c.capacity == 0 || m_header.records > c.capacity)
            throw corrupt(fmt::format("{} records in a capacity of {}", m_header.records,
                                      c.capacity));
        if (!(c.alpha >= 0.0f && c.alpha <= 1.0f)) throw corrupt(fmt::format("alpha {}", c.alpha));
        if (c.correlationDirections < 1 || c.correlationDirections > kMaxCorrelationDirections)
            throw corrupt(fmt::format("{} correlation directions", c.correlationDirections));
        if (c.neighbourCandidates < 1 || c.neighbourCandidates > kMaxNeighbourCandidates)
            throw corrupt(fmt::format("{} neighbour candidates", c.neighbourCandidates));
        if (!(std::isfinite(m_header.scale) && m_header.scale > 0.0f))
            throw corrupt(fmt::format("scale {}", m_header.scale));
        const uint64_t r2 = uint64_t(c.mapResolution) * uint64_t(c.mapResolution);
        if (m_header.texels == 0 || m_header.texels > r2)
            throw corrupt(fmt::format("{} texels per map at resolution {}", m_header.texels,
                                      c.mapResolution));
        // Sizes before anything is allocated from them: records <= 2^32 and sections
        // < 2^28 bytes, so the product cannot overflow 64 bits.
        const uint64_t expected =
            uint64_t(kHeaderBytes) + uint64_t(m_header.records) * sectionBytes(m_header.texels);
        if (m_fileBytes < expected)
            throw Error(fmt::format("{}: truncated cache file ({} bytes; {} records at map "
                                    "resolution {} need {})",
                                    m_path, m_fileBytes, m_header.records, c.mapResolution,
                                    expected));
        if (m_fileBytes > expected)
            throw corrupt(fmt::format("{} bytes after the last record", m_fileBytes - expected));
        // Counted, not built: a 72-byte file can name resolution 4096, whose layout costs
        // far more than the whole file is worth checking.
        if (const uint32_t stored = MapLayout::texelCountFor(c.mapResolution);
            stored != m_header.texels)
            throw corrupt(fmt::format("{} texels per map, but resolution {} stores {}",
                                      m_header.texels, c.mapResolution, stored));
    }

    void validate(const Entry& e, uint32_t index) const {
        auto bad = [&](const std::string& what) {
            return corrupt(fmt::format("record {} of {}: {}", index + 1, m_header.records, what));
        };
        const uint32_t capacity = m_header.config.capacity;
        if (e.slot >= capacity) throw bad(fmt::format("slot {} beyond capacity {}", e.slot, capacity));
        if (index > 0 && e.slot <= m_lastSlot) throw bad("slots out of order");
        if (!finite(e.p) || !finite(e.n) || std::abs(length(e.n) - 1.0f) > 1e-3f)
            throw bad("position or normal not finite or not unit");
        for (uint32_t s : e.neighbours)
            if (s != kInvalidId && s >= capacity) throw bad(fmt::format("neighbour slot {}", s));
        if (!std::isfinite(e.rho) || !std::isfinite(e.gamma) || !std::isfinite(e.utility))
            throw bad("rho, gamma or utility not finite");
    }

    std::string m_path;
    std::ifstream m_file;  // where the reader opened the file itself
    std::istream* m_in;
    uint64_t m_fileBytes = 0;
    Header m_header;
    uint32_t m_batchFirst = 0, m_batchCount = 0;  // the records in m_sections
    uint32_t m_lastSlot = 0;
    std::vector<unsigned char> m_sections;
    std::vector<uint8_t> m_intact;  // per section of the batch: its checksum matched
};

/// The file's header for `cache` (kHeaderBytes, its checksum included).
std::vector<unsigned char> encodeHeader(const VisibilityCache& cache, const Scene& scene,
                                        uint32_t records) {
    const CacheConfig& c = cache.config();
    ByteWriter h;
    h.bytes(kMagic, sizeof(kMagic));
    h.u32(kCacheFileVersion);
    h.u32(kHeaderBytes);
    h.u64(sceneFingerprint(scene));
    h.i32(c.mapResolution);
    h.u32(c.capacity);
    h.f32(c.alpha);
    h.i32(c.correlationDirections);
    h.i32(c.neighbourCandidates);
    h.f32(cache.scale());
    h.u32(records);
    h.u32(cache.layout().texelCount());
    h.u32(kEntryBytes);
    h.u32(0);  // reserved
    h.u64(fnv1a(h.data().data(), h.data().size()));
    return std::move(h.data());
}

/// Record `slot`'s section (sectionBytes of the layout: fields, maps, checksum) into `out`.
void encodeSection(const VisibilityCache& cache, uint32_t slot, unsigned char* out) {
    const uint32_t texels = cache.layout().texelCount();
    const Record& r = cache.record(slot);
    ByteWriter s;
    s.u32(slot);
    for (Vec3 v : {r.p, r.n}) {
        s.f32(v.x);
        s.f32(v.y);
        s.f32(v.z);
    }
    for (uint32_t n : r.neighbours) s.u32(n);
    s.f32(r.rho);
    s.f32(r.gamma);
    s.f32(cache.utility(slot));
    s.u32(r.serial);
    s.u32(0);  // flags: none defined yet (kept for later versions)
    assert(s.data().size() == kEntryBytes);
    std::memcpy(out, s.data().data(), kEntryBytes);
    unsigned char* maps = out + kEntryBytes;
    std::memcpy(maps, cache.texels(slot), size_t(texels) * sizeof(Texel));
    toLittleEndianTexels(maps, texels);
    const size_t body = kEntryBytes + size_t(texels) * sizeof(Texel);
    ByteWriter sum;
    sum.u64(fnv1a(out, body));
    std::memcpy(out + body, sum.data().data(), kChecksumBytes);
}

/// The cache a reader's file holds, for `scene`.
std::unique_ptr<VisibilityCache> readCache(CacheFileReader& reader, const Scene& scene) {
    const std::string& name = reader.name();
    const Header& h = reader.header();
    const uint64_t fingerprint = sceneFingerprint(scene);
    if (h.fingerprint != fingerprint)
        throw Error(fmt::format("{}: was built for another scene (fingerprint {:016x}, this "
                                "scene's is {:016x}); rebuild it with `viscache cache build`",
                                name, h.fingerprint, fingerprint));
    // Capacity is the one size the file's length does not bound (a cache may be mostly
    // empty): refuse what this machine cannot hold rather than fail inside the allocator.
    const size_t need = VisibilityCache::bytesPerRecord(h.config.mapResolution) * h.config.capacity;
    if (need > physicalMemoryBytes())
        throw Error(fmt::format("{}: the cache needs {:.1f} GiB ({} records), more than this "
                                "machine's memory",
                                name, double(need) / double(1ull << 30), h.config.capacity));

    auto cache = std::make_unique<VisibilityCache>(h.config);
    const uint32_t texels = h.texels;
    // Saved slot -> loaded slot. Slots are kept by filling the saved cache's free slots
    // below each record with placeholders removed at the end (a fresh cache hands slots out
    // in ascending order); the map keeps links right even if it handed them out otherwise.
    std::vector<uint32_t> slotOf(h.config.capacity, kInvalidId);
    std::vector<uint32_t> placeholders;
    uint32_t nextSlot = 0;
    std::vector<uint32_t> batchSlots;
    while (const uint32_t count = reader.readBatch()) {
        batchSlots.resize(count);
        for (uint32_t k = 0; k < count; ++k) {
            const Entry e = reader.section(k);
            for (; nextSlot < e.slot; ++nextSlot)
                placeholders.push_back(cache->addRecord(Vec3(), Vec3(0.0f, 0.0f, 1.0f)));
            const uint32_t slot = cache->addRecord(e.p, e.n);
            nextSlot = e.slot + 1;
            slotOf[e.slot] = slot;
            batchSlots[k] = slot;
            Record& r = cache->record(slot);
            // addRecord normalises n again, which may move it by an ulp: store the saved bits.
            r.n = e.n;
            r.frame = Frame::fromNormal(e.n);
            r.neighbours = e.neighbours;  // saved slots, mapped once every record is placed
            r.rho = e.rho;
            r.gamma = e.gamma;
            r.serial = e.serial;
            cache->addUtility(slot, e.utility);
        }
        // Every slot's maps are its own: copied on every core.
        tbb::parallel_for(uint32_t(0), count, [&](uint32_t k) {
            auto* t = reinterpret_cast<unsigned char*>(cache->texels(batchSlots[k]));
            std::memcpy(t, reader.texelBytes(k), size_t(texels) * sizeof(Texel));
            toLittleEndianTexels(t, texels);
            cache->syncDistances(batchSlots[k]);
        });
    }
    for (uint32_t s : placeholders) cache->removeRecord(s);
    // A link to a slot that held no record when saved (never written by refinement, which
    // relinks every record that pointed at a removed one) becomes "no neighbour".
    for (uint32_t s : cache->liveSlots())
        for (uint32_t& n : cache->record(s).neighbours)
            if (n != kInvalidId) n = slotOf[n];
    cache->setScale(h.scale);
    return cache;
}

}  // namespace

void saveCache(const VisibilityCache& cache, const Scene& scene, const std::string& path) {
    // Written under another name and renamed at the end: an interrupted or failed save must
    // not leave a truncated file where a good cache may have been.
    const std::string temp = path + ".partial";
    {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        if (!out) throw Error(path + ": cannot write the cache file");
        auto write = [&](const unsigned char* data, size_t bytes) {
            if (!out.write(reinterpret_cast<const char*>(data), std::streamsize(bytes)))
                throw Error(path + ": cannot write the cache file (disk full?)");
        };
        const std::vector<uint32_t> slots = cache.liveSlots();
        const std::vector<unsigned char> header = encodeHeader(cache, scene, uint32_t(slots.size()));
        write(header.data(), header.size());
        // Encoded (checksums included) on every core, a batch of sections at a time.
        const size_t section = size_t(sectionBytes(cache.layout().texelCount()));
        const size_t perBatch = sectionsPerBatch(cache.layout().texelCount());
        std::vector<unsigned char> batch(std::min(perBatch, slots.size()) * section);
        for (size_t first = 0; first < slots.size(); first += perBatch) {
            const size_t count = std::min(perBatch, slots.size() - first);
            tbb::parallel_for(size_t(0), count, [&](size_t k) {
                encodeSection(cache, slots[first + k], batch.data() + k * section);
            });
            write(batch.data(), count * section);
        }
        out.close();
        if (!out) throw Error(path + ": cannot write the cache file (disk full?)");
    }
    std::error_code ec;
    std::filesystem::rename(temp, path, ec);
    if (ec) {
        std::filesystem::remove(temp, ec);
        throw Error(path + ": cannot write the cache file (" + ec.message() + ")");
    }
}

LargeArray<char> cacheToBytes(const VisibilityCache& cache, const Scene& scene) {
    const std::vector<uint32_t> slots = cache.liveSlots();
    const std::vector<unsigned char> header = encodeHeader(cache, scene, uint32_t(slots.size()));
    const size_t section = size_t(sectionBytes(cache.layout().texelCount()));
    LargeArray<char> bytes(header.size() + slots.size() * section);
    std::memcpy(bytes.data(), header.data(), header.size());
    auto* sections = reinterpret_cast<unsigned char*>(bytes.data() + header.size());
    // The sections are independent (each has its own checksum): encoded on every core.
    tbb::parallel_for(size_t(0), slots.size(), [&](size_t i) {
        encodeSection(cache, slots[i], sections + i * section);
    });
    return bytes;
}

std::unique_ptr<VisibilityCache> cacheFromBytes(const char* data, size_t size,
                                                const std::string& name, const Scene& scene) {
    ByteView view(data, size);
    std::istream in(&view);
    CacheFileReader reader(name, in, size);
    return readCache(reader, scene);
}

std::unique_ptr<VisibilityCache> loadCache(const std::string& path, const Scene& scene) {
    CacheFileReader reader(path);
    return readCache(reader, scene);
}

CacheFileSummary readCacheSummary(const std::string& path) {
    CacheFileReader reader(path);
    const Header& h = reader.header();
    CacheFileSummary s;
    s.version = h.version;
    s.sceneFingerprint = h.fingerprint;
    s.config = h.config;
    s.scale = h.scale;
    s.fileBytes = reader.fileBytes();
    s.memoryBytes = VisibilityCache::bytesPerRecord(h.config.mapResolution) * h.config.capacity;
    s.rho.reserve(h.records);
    s.gamma.reserve(h.records);
    s.utility.reserve(h.records);
    while (const uint32_t count = reader.readBatch()) {
        for (uint32_t k = 0; k < count; ++k) {
            const Entry e = reader.section(k);  // its checksum was verified, maps included
            s.rho.push_back(e.rho);
            s.gamma.push_back(e.gamma);
            s.utility.push_back(e.utility);
        }
    }
    return s;
}

}  // namespace viscache
