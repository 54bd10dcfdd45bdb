#include "viscache/scene/ply.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <type_traits>

#include "viscache/util/error.h"
#include "viscache/util/log.h"
#include "viscache/util/text_file.h"

namespace viscache {

namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };
enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::Float32;       ///< value type (list items for lists)
    bool isList = false;
    PlyType countType = PlyType::UInt8;    ///< lists only
};

struct PlyElement {
    std::string name;
    uint64_t count = 0;
    std::vector<PlyProperty> properties;
};

bool parseType(const std::string& s, PlyType& t) {
    struct Entry { const char* name; PlyType type; };
    static const Entry table[] = {
        {"char", PlyType::Int8},     {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
        {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},     {"int16", PlyType::Int16},
        {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
        {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
        {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
        {"float64", PlyType::Float64}};
    for (const Entry& e : table)
        if (s == e.name) {
            t = e.type;
            return true;
        }
    return false;
}

size_t sizeOf(PlyType t) {
    switch (t) {
        case PlyType::Int8: case PlyType::UInt8: return 1;
        case PlyType::Int16: case PlyType::UInt16: return 2;
        case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
        case PlyType::Float64: return 8;
    }
    return 1;
}

bool isInteger(PlyType t) { return t != PlyType::Float32 && t != PlyType::Float64; }

/// Range of an integer type, for validating ascii values.
void rangeOf(PlyType t, double& lo, double& hi) {
    switch (t) {
        case PlyType::Int8: lo = -128; hi = 127; break;
        case PlyType::UInt8: lo = 0; hi = 255; break;
        case PlyType::Int16: lo = -32768; hi = 32767; break;
        case PlyType::UInt16: lo = 0; hi = 65535; break;
        case PlyType::Int32: lo = -2147483648.0; hi = 2147483647.0; break;
        case PlyType::UInt32: lo = 0; hi = 4294967295.0; break;
        default: lo = -std::numeric_limits<double>::max(); hi = -lo; break;
    }
}

/// Fixed-size binary values, bounds-checked, either byte order.
class BinaryReader {
public:
    BinaryReader(std::string_view data, bool bigEndian) : m_data(data), m_big(bigEndian) {}

    bool read(PlyType t, double& out) {
        size_t n = sizeOf(t);
        m_last = m_pos;
        if (m_data.size() - m_pos < n) return false;
        unsigned char b[8];
        std::memcpy(b, m_data.data() + m_pos, n);
        m_pos += n;
        if (m_big) std::reverse(b, b + n);  // the host is little endian (x86, arm64)
        switch (t) {
            case PlyType::Int8: out = int8_t(b[0]); break;
            case PlyType::UInt8: out = b[0]; break;
            case PlyType::Int16: { int16_t v; std::memcpy(&v, b, 2); out = v; break; }
            case PlyType::UInt16: { uint16_t v; std::memcpy(&v, b, 2); out = v; break; }
            case PlyType::Int32: { int32_t v; std::memcpy(&v, b, 4); out = v; break; }
            case PlyType::UInt32: { uint32_t v; std::memcpy(&v, b, 4); out = v; break; }
            case PlyType::Float32: { float v; std::memcpy(&v, b, 4); out = v; break; }
            case PlyType::Float64: { double v; std::memcpy(&v, b, 8); out = v; break; }
        }
        return true;
    }
    /// Whether `count` items of `itemBytes` bytes can still fit (checked before looping).
    bool canHold(uint64_t count, uint64_t itemBytes) const {
        return itemBytes == 0 || count <= (m_data.size() - m_pos) / itemBytes;
    }
    size_t remaining() const { return m_data.size() - m_pos; }
    /// Offset in the body where the value read last starts (cut off or not).
    size_t lastOffset() const { return m_last; }

private:
    std::string_view m_data;
    size_t m_pos = 0, m_last = 0;
    bool m_big;
};

/// Whitespace-separated ascii values.
class AsciiReader {
public:
    /// `firstLine`: the file's line number where `data` begins.
    AsciiReader(std::string_view data, int firstLine) : m_data(data), m_line(firstLine) {}

    /// False at the end of data; throws via `bad` for values that are not numbers of type t.
    bool read(PlyType t, double& out, bool& bad) {
        bad = false;
        while (m_pos < m_data.size() && std::isspace(static_cast<unsigned char>(m_data[m_pos]))) {
            if (m_data[m_pos] == '\n') {
                m_line += m_line < INT_MAX ? 1 : 0;
                m_lineStart = m_pos + 1;
            }
            ++m_pos;
        }
        m_column = int(std::min<size_t>(m_pos - m_lineStart, INT_MAX - 1)) + 1;
        if (m_pos >= m_data.size()) return false;
        size_t start = m_pos;
        while (m_pos < m_data.size() && !std::isspace(static_cast<unsigned char>(m_data[m_pos])))
            ++m_pos;
        std::string_view word = m_data.substr(start, m_pos - start);
        auto res = std::from_chars(word.data(), word.data() + word.size(), out);
        if (res.ec != std::errc() || res.ptr != word.data() + word.size() || !std::isfinite(out)) {
            bad = true;
            return true;
        }
        if (isInteger(t)) {
            double lo, hi;
            rangeOf(t, lo, hi);
            if (out != std::floor(out) || out < lo || out > hi) bad = true;
        }
        return true;
    }
    /// Each ascii value needs at least one character and a separator.
    bool canHold(uint64_t count, uint64_t valuesPerItem) const {
        return valuesPerItem == 0 || count <= (m_data.size() - m_pos + 1) / (2 * valuesPerItem);
    }
    size_t remaining() const { return m_data.size() - m_pos; }
    /// Line and column of the value read last (or of the end, if there was none).
    int line() const { return m_line; }
    int column() const { return m_column; }

private:
    std::string_view m_data;
    size_t m_pos = 0, m_lineStart = 0;
    int m_line, m_column = 1;
};

struct Header {
    PlyFormat format = PlyFormat::Ascii;
    std::vector<PlyElement> elements;
    size_t bodyOffset = 0;
    int bodyLine = 0;  ///< line number of the body's first line (ascii)
};

Header parseHeader(std::string_view data, const std::string& name) {
    Header h;
    size_t pos = 0;
    int lineNo = 0;
    auto fail = [&](const std::string& what) -> Error {
        return Error(SourceLocation{name, lineNo, 0}, what);
    };
    bool sawFormat = false;
    while (true) {
        if (pos >= data.size()) throw fail("truncated PLY header (no end_header)");
        size_t nl = data.find('\n', pos);
        size_t end = nl == std::string_view::npos ? data.size() : nl;
        std::string line(data.substr(pos, end - pos));
        pos = nl == std::string_view::npos ? data.size() : nl + 1;
        ++lineNo;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream words(line);
        std::string key;
        words >> key;
        if (lineNo == 1) {
            if (key != "ply") throw fail("not a PLY file (missing 'ply' magic)");
            continue;
        }
        if (key.empty() || key == "comment" || key == "obj_info") continue;
        if (key == "end_header") {
            if (!sawFormat) throw fail("PLY header has no format line");
            h.bodyOffset = pos;
            h.bodyLine = lineNo + 1;
            return h;
        }
        if (key == "format") {
            std::string fmtName;
            words >> fmtName;
            if (fmtName == "ascii") h.format = PlyFormat::Ascii;
            else if (fmtName == "binary_little_endian") h.format = PlyFormat::BinaryLittleEndian;
            else if (fmtName == "binary_big_endian") h.format = PlyFormat::BinaryBigEndian;
            else throw fail(fmt::format("unsupported PLY format '{}'", fmtName));
            sawFormat = true;
        } else if (key == "element") {
            PlyElement e;
            std::string count;
            words >> e.name >> count;
            auto res = std::from_chars(count.data(), count.data() + count.size(), e.count);
            if (e.name.empty() || res.ec != std::errc() || res.ptr != count.data() + count.size())
                throw fail(fmt::format("malformed element line '{}'", line));
            h.elements.push_back(std::move(e));
        } else if (key == "property") {
            if (h.elements.empty()) throw fail("property before any element");
            PlyElement& e = h.elements.back();
            PlyProperty p;
            std::string type;
            words >> type;
            if (type == "list") {
                std::string countType, itemType;
                words >> countType >> itemType >> p.name;
                p.isList = true;
                if (!parseType(countType, p.countType) || !parseType(itemType, p.type))
                    throw fail(fmt::format("element '{}': unsupported property type in '{}'",
                                           e.name, line));
                if (!isInteger(p.countType))
                    throw fail(fmt::format("element '{}': list count type of '{}' must be an "
                                           "integer type", e.name, p.name));
            } else {
                words >> p.name;
                if (!parseType(type, p.type))
                    throw fail(fmt::format("element '{}': unsupported property type '{}'",
                                           e.name, type));
            }
            if (p.name.empty()) throw fail("property without a name");
            e.properties.push_back(std::move(p));
        } else {
            throw fail(fmt::format("unknown keyword '{}'", key));
        }
    }
}

/// Slot of a vertex property in (x y z nx ny nz u v), or -1 for others.
int vertexSlot(const std::string& n) {
    static const char* names[][4] = {
        {"x", nullptr}, {"y", nullptr}, {"z", nullptr}, {"nx", nullptr}, {"ny", nullptr},
        {"nz", nullptr}, {"u", "s", "texture_u", "texture_s"}, {"v", "t", "texture_v", "texture_t"}};
    for (int slot = 0; slot < 8; ++slot)
        for (const char* alias : names[slot])
            if (alias && n == alias) return slot;
    return -1;
}

/// Adapts both readers to one interface that throws on truncation or bad values.
template <typename Reader>
struct Source {
    Reader& reader;
    const std::string& file;
    const PlyElement* element = nullptr;
    uint64_t entry = 0;

    size_t bodyOffset = 0;  // where the body starts in the file

    /// Names the line and column of the value read last (ascii) or its byte offset (binary).
    Error error(const std::string& what) const {
        const std::string message =
            fmt::format("element '{}' entry {}: {}", element->name, entry, what);
        if constexpr (std::is_same_v<Reader, AsciiReader>)
            return Error(SourceLocation{file, reader.line(), reader.column()}, message);
        else
            return Error(SourceLocation{file, 0, 0},
                         fmt::format("{} (at byte {})", message, bodyOffset + reader.lastOffset()));
    }
    double read(PlyType t) {
        double v = 0;
        if constexpr (std::is_same_v<Reader, AsciiReader>) {
            bool bad;
            if (!reader.read(t, v, bad)) throw error("unexpected end of file (truncated)");
            if (bad) throw error("invalid value for its declared type");
        } else {
            if (!reader.read(t, v)) throw error("unexpected end of file (truncated)");
        }
        return v;
    }
    /// Reads a list count and checks that that many items can still be in the file.
    uint64_t readCount(const PlyProperty& p) {
        double c = read(p.countType);
        if (c < 0) throw error(fmt::format("negative list length {} for '{}'", c, p.name));
        uint64_t n = uint64_t(c);
        bool fits;
        if constexpr (std::is_same_v<Reader, AsciiReader>) fits = reader.canHold(n, 1);
        else fits = reader.canHold(n, sizeOf(p.type));
        if (!fits) throw error(fmt::format("list '{}' of {} items does not fit in the file (truncated or corrupt)", p.name, n));
        return n;
    }
};

/// Minimum bytes (binary) or values (ascii) one entry of `e` occupies.
uint64_t minEntrySize(const PlyElement& e, bool binary) {
    uint64_t n = 0;
    for (const PlyProperty& p : e.properties)
        n += binary ? sizeOf(p.isList ? p.countType : p.type) : 1;
    return n;
}

template <typename Reader>
PlyMesh readBody(Reader& reader, const Header& h, const std::string& name, bool binary) {
    PlyMesh mesh;
    Source<Reader> src{reader, name};
    src.bodyOffset = h.bodyOffset;
    auto fail = [&](const std::string& what) { return Error(SourceLocation{name, 0, 0}, what); };
    bool sawVertex = false;
    size_t skippedPolygons = 0;
    for (const PlyElement& e : h.elements) {
        src.element = &e;
        if (e.properties.empty() || e.count == 0) continue;
        if (!reader.canHold(e.count, minEntrySize(e, binary)))
            throw fail(fmt::format("element '{}' declares {} entries, more than the file holds "
                                   "(truncated or corrupt)", e.name, e.count));
        if (e.name == "vertex") {
            if (sawVertex) throw fail("more than one 'vertex' element");
            sawVertex = true;
            int slots[8];
            std::fill(slots, slots + 8, -1);
            std::vector<int> slotOf(e.properties.size(), -1);
            for (size_t i = 0; i < e.properties.size(); ++i) {
                if (e.properties[i].isList) continue;
                int s = vertexSlot(e.properties[i].name);
                if (s >= 0 && slots[s] < 0) {
                    slots[s] = int(i);
                    slotOf[i] = s;
                }
            }
            if (slots[0] < 0 || slots[1] < 0 || slots[2] < 0)
                throw fail("element 'vertex' lacks x, y, z properties");
            bool hasN = slots[3] >= 0 && slots[4] >= 0 && slots[5] >= 0;
            bool hasUv = slots[6] >= 0 && slots[7] >= 0;
            mesh.positions.resize(e.count);
            if (hasN) mesh.normals.resize(e.count);
            if (hasUv) mesh.uvs.resize(e.count);
            for (uint64_t i = 0; i < e.count; ++i) {
                src.entry = i;
                double v[8] = {0, 0, 0, 0, 0, 0, 0, 0};
                for (size_t k = 0; k < e.properties.size(); ++k) {
                    const PlyProperty& p = e.properties[k];
                    if (p.isList) {
                        uint64_t n = src.readCount(p);
                        for (uint64_t j = 0; j < n; ++j) src.read(p.type);
                        continue;
                    }
                    double x = src.read(p.type);
                    if (slotOf[k] >= 0) v[slotOf[k]] = x;
                }
                mesh.positions[i] = Vec3(float(v[0]), float(v[1]), float(v[2]));
                if (hasN) mesh.normals[i] = Vec3(float(v[3]), float(v[4]), float(v[5]));
                if (hasUv) mesh.uvs[i] = Vec2(float(v[6]), float(v[7]));
            }
        } else if (e.name == "face") {
            int listIndex = -1;
            for (size_t k = 0; k < e.properties.size(); ++k)
                if (e.properties[k].name == "vertex_indices" || e.properties[k].name == "vertex_index") {
                    listIndex = int(k);
                    break;
                }
            if (listIndex < 0 || !e.properties[listIndex].isList)
                throw fail("element 'face' has no 'vertex_indices' list");
            if (!isInteger(e.properties[listIndex].type))
                throw fail("element 'face': 'vertex_indices' must hold integers");
            mesh.indices.reserve(size_t(std::min<uint64_t>(e.count, reader.remaining())) * 3);
            std::vector<uint32_t> poly;
            for (uint64_t i = 0; i < e.count; ++i) {
                src.entry = i;
                for (size_t k = 0; k < e.properties.size(); ++k) {
                    const PlyProperty& p = e.properties[k];
                    if (!p.isList) {
                        src.read(p.type);
                        continue;
                    }
                    uint64_t n = src.readCount(p);
                    if (int(k) != listIndex) {
                        for (uint64_t j = 0; j < n; ++j) src.read(p.type);
                        continue;
                    }
                    poly.clear();
                    // Vertices read already (the usual order): an index out of range is
                    // reported at its place, if its face is used (3 or more vertices).
                    std::optional<Error> outOfRange;
                    for (uint64_t j = 0; j < n; ++j) {
                        double idx = src.read(p.type);
                        if (idx < 0) throw src.error(fmt::format("negative vertex index {}", idx));
                        if (sawVertex && !outOfRange && idx >= double(mesh.positions.size()))
                            outOfRange =
                                src.error(fmt::format("vertex index {} out of range ({} vertices)",
                                                      idx, mesh.positions.size()));
                        poly.push_back(uint32_t(idx));
                    }
                    if (poly.size() < 3) {
                        ++skippedPolygons;
                        continue;
                    }
                    if (outOfRange) throw *outOfRange;
                    // Quads become (0 1 2) (0 2 3); larger convex polygons fan the same way.
                    for (size_t j = 1; j + 1 < poly.size(); ++j) {
                        mesh.indices.push_back(poly[0]);
                        mesh.indices.push_back(poly[j]);
                        mesh.indices.push_back(poly[j + 1]);
                    }
                }
            }
        } else {
            // Elements we do not use (edges, materials, ...) are read to stay in step.
            for (uint64_t i = 0; i < e.count; ++i) {
                src.entry = i;
                for (const PlyProperty& p : e.properties) {
                    uint64_t n = p.isList ? src.readCount(p) : 1;
                    for (uint64_t j = 0; j < n; ++j) src.read(p.type);
                }
            }
        }
    }
    if (!sawVertex) throw fail("no 'vertex' element");
    for (uint32_t idx : mesh.indices)
        if (idx >= mesh.positions.size())
            throw fail(fmt::format("element 'face': vertex index {} out of range ({} vertices)",
                                   idx, mesh.positions.size()));
    if (skippedPolygons > 0)
        warn("{}: skipped {} faces with fewer than 3 vertices", name, skippedPolygons);
    return mesh;
}

}  // namespace

PlyMesh parsePly(std::string_view data, const std::string& name) {
    Header h = parseHeader(data, name);
    std::string_view body = data.substr(h.bodyOffset);
    if (h.format == PlyFormat::Ascii) {
        AsciiReader reader(body, h.bodyLine);
        return readBody(reader, h, name, false);
    }
    BinaryReader reader(body, h.format == PlyFormat::BinaryBigEndian);
    return readBody(reader, h, name, true);
}

PlyMesh readPly(const std::string& path) {
    return parsePly(readTextFile(path, "PLY file"), path);
}

}  // namespace viscache
