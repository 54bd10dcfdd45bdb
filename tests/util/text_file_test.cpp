#include "viscache/util/text_file.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "support/temp_files.h"

namespace viscache {
namespace {

namespace fs = std::filesystem;

TEST(TextFile, ReadsEveryByte) {
    const fs::path p = test::freshTempDirForCurrentTest() / "bytes.txt";
    const std::string content("line one\r\nline two\n\0after a NUL", 30);
    test::writeTextFile(p, content);
    EXPECT_EQ(readTextFile(p.string(), "test file"), content);
}

TEST(TextFile, AnAbsentFileIsMissingAtThePlaceThatNamedIt) {
    const std::string absent = (test::freshTempDirForCurrentTest() / "absent.pbrt").string();
    const SourceLocation include{"scene.pbrt", 7, 3};
    try {
        readTextFile(absent, "pbrt file", &include);
        FAIL() << "no error";
    } catch (const MissingFileError& e) {
        EXPECT_EQ(e.path(), absent);
        EXPECT_EQ(std::string(e.what()).rfind("scene.pbrt:7:3: ", 0), 0u) << e.what();
    }
    // Named by no other file: the error names the file itself.
    try {
        readTextFile(absent, "camera path");
        FAIL() << "no error";
    } catch (const MissingFileError& e) {
        EXPECT_EQ(std::string(e.what()).rfind(absent + ": ", 0), 0u) << e.what();
    }
}

TEST(TextFile, ADirectoryIsRefusedRatherThanReadAsEmpty) {
    const fs::path dir = test::freshTempDirForCurrentTest() / "a-directory";
    fs::create_directories(dir);
    try {
        readTextFile(dir.string(), "camera path");
        FAIL() << "no error";
    } catch (const MissingFileError&) {
        FAIL() << "a directory is not a missing file";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("is a directory, not a camera path"), std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace viscache
