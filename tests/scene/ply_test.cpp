// The PLY reader: ascii and binary layouts, polygon splitting, and refusal of malformed
// files without reading out of bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "viscache/scene/ply.h"
#include "viscache/util/error.h"

namespace viscache {
namespace {

template <typename T>
void put(std::string& out, T v, bool bigEndian = false) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (bigEndian) std::reverse(b, b + sizeof(T));
    out.append(b, sizeof(T));
}

std::string errorOf(const std::string& data) {
    try {
        parsePly(data, "mesh.ply");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

const char* kAsciiQuad =
    "ply\n"
    "format ascii 1.0\n"
    "comment a unit quad and a triangle\n"
    "element vertex 5\n"
    "property float x\nproperty float y\nproperty float z\n"
    "property float nx\nproperty float ny\nproperty float nz\n"
    "property float u\nproperty float v\n"
    "element face 2\n"
    "property list uchar int vertex_indices\n"
    "end_header\n"
    "0 0 0  0 0 1  0 0\n"
    "1 0 0  0 0 1  1 0\n"
    "1 1 0  0 0 1  1 1\n"
    "0 1 0  0 0 1  0 1\n"
    "2 2 2  1 0 0  .5 .5\n"
    "4 0 1 2 3\n"
    "3 2 3 4\n";

TEST(Ply, AsciiQuadIsSplitIntoTwoTriangles) {
    PlyMesh m = parsePly(kAsciiQuad, "quad.ply");
    ASSERT_EQ(m.positions.size(), 5u);
    EXPECT_EQ(m.positions[2], Vec3(1, 1, 0));
    ASSERT_EQ(m.normals.size(), 5u);
    EXPECT_EQ(m.normals[4], Vec3(1, 0, 0));
    ASSERT_EQ(m.uvs.size(), 5u);
    EXPECT_FLOAT_EQ(m.uvs[4].x, 0.5f);
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 2, 3, 4}));
}

TEST(Ply, PolygonsAreFanTriangulatedAndAliasesRead) {
    std::string data =
        "ply\nformat ascii 1.0\nelement vertex 5\n"
        "property double x\nproperty double y\nproperty double z\n"
        "property float s\nproperty float t\n"
        "element face 1\nproperty list uint8 uint32 vertex_index\nend_header\n"
        "0 0 0 0 0\n1 0 0 .1 .2\n1 1 0 0 0\n.5 2 0 0 0\n0 1 0 0 0\n"
        "5 0 1 2 3 4\n";
    PlyMesh m = parsePly(data, "pentagon.ply");
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
    ASSERT_EQ(m.uvs.size(), 5u);
    EXPECT_FLOAT_EQ(m.uvs[1].y, 0.2f);
    EXPECT_TRUE(m.normals.empty());
}

/// A binary file with extra properties and elements that the reader must step over.
std::string binaryFile(bool bigEndian) {
    std::string d = std::string("ply\nformat ") +
                    (bigEndian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\n"
                    "element vertex 4\n"
                    "property float x\nproperty float y\nproperty float z\n"
                    "property uchar red\n"
                    "property list uchar float extra\n"
                    "property float texture_u\nproperty float texture_v\n"
                    "element face 2\n"
                    "property short flags\n"
                    "property list ushort uint vertex_indices\n"
                    "element edge 1\nproperty int a\nproperty int b\n"
                    "end_header\n";
    const float pos[4][3] = {{0, 0, 0}, {2, 0, 0}, {2, 3, 0}, {0, 3, 0}};
    for (int i = 0; i < 4; ++i) {
        for (float c : pos[i]) put(d, c, bigEndian);
        put<uint8_t>(d, 200);
        put<uint8_t>(d, uint8_t(i % 2 ? 2 : 0));  // a list of 0 or 2 floats
        for (int k = 0; k < (i % 2 ? 2 : 0); ++k) put(d, 9.0f, bigEndian);
        put(d, float(i) * 0.25f, bigEndian);
        put(d, 1.0f, bigEndian);
    }
    put<int16_t>(d, -7, bigEndian);
    put<uint16_t>(d, 3, bigEndian);
    for (uint32_t i : {0u, 1u, 2u}) put(d, i, bigEndian);
    put<int16_t>(d, 1, bigEndian);
    put<uint16_t>(d, 4, bigEndian);
    for (uint32_t i : {0u, 1u, 2u, 3u}) put(d, i, bigEndian);
    put<int32_t>(d, 0, bigEndian);
    put<int32_t>(d, 1, bigEndian);
    return d;
}

TEST(Ply, BinaryLittleEndianSkipsUnusedPropertiesAndElements) {
    PlyMesh m = parsePly(binaryFile(false), "bin.ply");
    ASSERT_EQ(m.positions.size(), 4u);
    EXPECT_EQ(m.positions[2], Vec3(2, 3, 0));
    EXPECT_EQ(m.positions[3], Vec3(0, 3, 0));
    ASSERT_EQ(m.uvs.size(), 4u);
    EXPECT_FLOAT_EQ(m.uvs[3].x, 0.75f);
    EXPECT_FLOAT_EQ(m.uvs[3].y, 1.0f);
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 1, 2, 0, 2, 3}));
}

TEST(Ply, BinaryBigEndianReadsTheSameMesh) {
    PlyMesh le = parsePly(binaryFile(false), "le.ply");
    PlyMesh be = parsePly(binaryFile(true), "be.ply");
    EXPECT_EQ(be.positions, le.positions);
    EXPECT_EQ(be.indices, le.indices);
}

TEST(Ply, TruncatedBinaryIsAnErrorNamingFileAndElement) {
    std::string full = binaryFile(false);
    size_t header = full.find("end_header\n") + 11;
    // Cut inside the vertices, then inside the faces: every prefix must fail cleanly.
    for (size_t cut = header; cut < full.size(); ++cut) {
        std::string msg = errorOf(full.substr(0, cut));
        ASSERT_NE(msg.find("mesh.ply"), std::string::npos) << cut << ": " << msg;
        ASSERT_TRUE(msg.find("element 'vertex'") != std::string::npos ||
                    msg.find("element 'face'") != std::string::npos ||
                    msg.find("element 'edge'") != std::string::npos)
            << cut << ": " << msg;
    }
}

TEST(Ply, TruncatedAsciiIsAnError) {
    std::string data(kAsciiQuad);
    std::string msg = errorOf(data.substr(0, data.size() - 4));
    EXPECT_NE(msg.find("mesh.ply"), std::string::npos) << msg;
    EXPECT_NE(msg.find("element 'face'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
}

TEST(Ply, HugeHeaderCountIsRefusedBeforeAllocating) {
    std::string d =
        "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000000\n"
        "property float x\nproperty float y\nproperty float z\nend_header\n";
    put(d, 1.0f);
    std::string msg = errorOf(d);
    EXPECT_NE(msg.find("element 'vertex' declares 4000000000000 entries"), std::string::npos) << msg;
}

TEST(Ply, HugeListCountIsRefused) {
    std::string d =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
        "property float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uint int vertex_indices\nend_header\n";
    for (int i = 0; i < 9; ++i) put(d, 0.0f);
    put<uint32_t>(d, 0xffffffffu);
    put<int32_t>(d, 0);
    std::string msg = errorOf(d);
    EXPECT_NE(msg.find("does not fit"), std::string::npos) << msg;
}

TEST(Ply, IndexOutOfRangeIsAnError) {
    std::string data(kAsciiQuad);
    data.replace(data.rfind("3 2 3 4"), 7, "3 2 3 5");
    std::string msg = errorOf(data);
    EXPECT_NE(msg.find("vertex index 5 out of range (5 vertices)"), std::string::npos) << msg;
}

/// "mesh.ply:L:C:" of the first character of `token`'s last occurrence in `data`.
std::string placeOf(const std::string& data, const std::string& token) {
    size_t at = data.rfind(token);
    size_t lineStart = data.rfind('\n', at);
    lineStart = lineStart == std::string::npos ? 0 : lineStart + 1;
    long line = 1 + std::count(data.begin(), data.begin() + long(at), '\n');
    return "mesh.ply:" + std::to_string(line) + ":" + std::to_string(at - lineStart + 1) + ":";
}

TEST(Ply, ErrorsNameTheLineOrByte) {
    // Ascii values by line and column, header lines by line, binary values by byte offset:
    // each expected place is found in the input itself.
    auto expectError = [](const std::string& data, const std::string& text) {
        EXPECT_NE(errorOf(data).find(text), std::string::npos) << errorOf(data);
    };
    std::string index(kAsciiQuad);
    index.replace(index.rfind("3 2 3 4"), 7, "3 2 3 55");
    expectError(index, placeOf(index, "55") + " element 'face' entry 1: vertex index 55");
    std::string value(kAsciiQuad);
    value.replace(value.find("1 1 0  0 0 1"), 1, "x1");
    expectError(value, placeOf(value, "x1") + " element 'vertex' entry 2: invalid value");
    expectError("ply\nformat ascii 1.0\nelement vertex 1\nproperty half x\nend_header\n",
                "mesh.ply:4: element 'vertex': unsupported property type");

    std::string binary =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
        "property float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    for (int i = 0; i < 9; ++i) put(binary, 0.0f);
    put<uint8_t>(binary, 3);
    put<int32_t>(binary, 0);
    const size_t badAt = binary.size();
    put<int32_t>(binary, 7);
    put<int32_t>(binary, 1);
    expectError(binary,
                "vertex index 7 out of range (3 vertices) (at byte " + std::to_string(badAt) + ")");
}

TEST(Ply, FacesOfTwoVerticesAreSkippedWhateverTheirIndices) {
    // A face that is skipped (fewer than 3 vertices) is not checked, vertices first or not.
    std::string data(kAsciiQuad);
    data.replace(data.rfind("3 2 3 4"), 7, "2 2 9");
    PlyMesh m = parsePly(data, "mesh.ply");
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
}

TEST(Ply, NegativeIndexIsAnError) {
    std::string data(kAsciiQuad);
    data.replace(data.rfind("3 2 3 4"), 7, "3 2 -3 4");
    EXPECT_NE(errorOf(data).find("negative vertex index"), std::string::npos);
}

TEST(Ply, HeaderProblemsAreErrors) {
    const std::pair<std::string, std::string> cases[] = {
        {"plx\n", "missing 'ply' magic"},
        {"ply\nformat ascii 1.0\nelement vertex 1\n", "no end_header"},
        {"ply\nformat ascii 1.0\nelement vertex 1\nproperty half x\nend_header\n",
         "element 'vertex': unsupported property type 'half'"},
        {"ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\nend_header\n",
         "must be an integer type"},
        {"ply\nformat ascii 1.0\nelement vertex -3\nend_header\n", "malformed element line"},
        {"ply\nformat binary_middle_endian 1.0\nend_header\n", "unsupported PLY format"},
        {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n",
         "lacks x, y, z"},
        {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty int n\nend_header\n0 0 0 1 0 0 0 1 0 3\n",
         "no 'vertex_indices' list"},
    };
    for (const auto& [data, what] : cases) {
        std::string msg = errorOf(data);
        EXPECT_NE(msg.find("mesh.ply"), std::string::npos) << msg;
        EXPECT_NE(msg.find(what), std::string::npos) << "expected '" << what << "', got: " << msg;
    }
}

TEST(Ply, AsciiValueOutOfItsTypeRangeIsAnError) {
    std::string data(kAsciiQuad);
    data.replace(data.rfind("3 2 3 4"), 1, "300");  // uchar count
    EXPECT_NE(errorOf(data).find("invalid value"), std::string::npos);
}

TEST(Ply, ReadPlyFromFileAndMissingFile) {
    std::filesystem::path p = std::filesystem::path(testing::TempDir()) / "viscache_ply_test.ply";
    std::ofstream(p, std::ios::binary) << binaryFile(false);
    EXPECT_EQ(readPly(p.string()).indices.size(), 9u);
    EXPECT_THROW(readPly(p.string() + ".absent"), MissingFileError);
}

}  // namespace
}  // namespace viscache
