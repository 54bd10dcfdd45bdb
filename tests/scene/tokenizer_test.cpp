// pbrt-v3 tokens and their file:line:column locations.
#include <gtest/gtest.h>

#include <vector>

#include "viscache/scene/tokenizer.h"

namespace viscache {
namespace {

std::vector<Token> tokenize(const std::string& text) {
    Tokenizer t(text, "t.pbrt");
    std::vector<Token> out;
    while (true) {
        Token tok = t.next();
        if (tok.kind == TokenKind::End) break;
        out.push_back(tok);
    }
    return out;
}

std::string errorOf(const std::string& text) {
    try {
        tokenize(text);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(Tokenizer, KindsValuesAndColumns) {
    auto toks = tokenize("Shape \"sphere\" [ 1 -2.5 .5e1 ] true");
    ASSERT_EQ(toks.size(), 8u);
    EXPECT_EQ(toks[0].kind, TokenKind::Identifier);
    EXPECT_EQ(toks[0].text, "Shape");
    EXPECT_EQ(toks[1].kind, TokenKind::String);
    EXPECT_EQ(toks[1].text, "sphere");
    EXPECT_EQ(toks[1].location.column, 7);
    EXPECT_EQ(toks[2].kind, TokenKind::LeftBracket);
    EXPECT_EQ(toks[2].location.column, 16);
    EXPECT_EQ(toks[3].kind, TokenKind::Number);
    EXPECT_DOUBLE_EQ(toks[3].number, 1.0);
    EXPECT_DOUBLE_EQ(toks[4].number, -2.5);
    EXPECT_DOUBLE_EQ(toks[5].number, 5.0);
    EXPECT_EQ(toks[6].kind, TokenKind::RightBracket);
    EXPECT_EQ(toks[7].kind, TokenKind::Identifier);
    EXPECT_EQ(toks[7].text, "true");
    for (const Token& t : toks) {
        EXPECT_EQ(t.location.file, "t.pbrt");
        EXPECT_EQ(t.location.line, 1);
    }
}

TEST(Tokenizer, LinesAndCommentsAreTracked) {
    auto toks = tokenize("# a comment \"not a string\n  WorldBegin # trailing\n\tShape\n");
    ASSERT_EQ(toks.size(), 2u);
    EXPECT_EQ(toks[0].text, "WorldBegin");
    EXPECT_EQ(toks[0].location.line, 2);
    EXPECT_EQ(toks[0].location.column, 3);
    EXPECT_EQ(toks[1].text, "Shape");
    EXPECT_EQ(toks[1].location.line, 3);
    EXPECT_EQ(toks[1].location.column, 2);
    EXPECT_EQ(toks[1].location.toString(), "t.pbrt:3:2");
}

TEST(Tokenizer, AdjacentDelimitersSplitTokens) {
    auto toks = tokenize("[1 2]\"a\"[\"b\"]");
    ASSERT_EQ(toks.size(), 8u);
    EXPECT_EQ(toks[2].kind, TokenKind::Number);
    EXPECT_DOUBLE_EQ(toks[2].number, 2.0);
    EXPECT_EQ(toks[3].kind, TokenKind::RightBracket);
    EXPECT_EQ(toks[4].text, "a");
    EXPECT_EQ(toks[6].text, "b");
}

TEST(Tokenizer, StringEscapesAreDecoded) {
    auto toks = tokenize(R"("a\"b\\c\nd\te")");
    ASSERT_EQ(toks.size(), 1u);
    EXPECT_EQ(toks[0].text, "a\"b\\c\nd\te");
}

TEST(Tokenizer, UnterminatedStringReportsWhereItStarts) {
    std::string msg = errorOf("WorldBegin\nShape \"trianglemesh");
    EXPECT_NE(msg.find("t.pbrt:2:7"), std::string::npos) << msg;
    EXPECT_NE(msg.find("unterminated string"), std::string::npos) << msg;
}

TEST(Tokenizer, StringEndingAtNewlineIsUnterminated) {
    std::string msg = errorOf("Shape \"sphere\nWorldEnd \"x\"");
    EXPECT_NE(msg.find("t.pbrt:1:7"), std::string::npos) << msg;
    EXPECT_NE(msg.find("unterminated"), std::string::npos) << msg;
}

TEST(Tokenizer, UnknownEscapeIsAnError) {
    std::string msg = errorOf("\"a\\qb\"");
    EXPECT_NE(msg.find("t.pbrt:1:3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("escape"), std::string::npos) << msg;
}

TEST(Tokenizer, InvalidNumbersAreErrors) {
    for (const char* bad : {"1.2.3", "-", "12abc", "1e999"}) {
        std::string msg = errorOf(std::string("  ") + bad);
        EXPECT_NE(msg.find("t.pbrt:1:3"), std::string::npos) << bad << ": " << msg;
        EXPECT_NE(msg.find("invalid number"), std::string::npos) << bad << ": " << msg;
    }
}

TEST(Tokenizer, PeekDoesNotConsumeAndEndRepeats) {
    Tokenizer t("Identity 3", "t.pbrt");
    EXPECT_EQ(t.peek().text, "Identity");
    EXPECT_EQ(t.peek().text, "Identity");
    EXPECT_EQ(t.next().text, "Identity");
    EXPECT_DOUBLE_EQ(t.next().number, 3.0);
    EXPECT_EQ(t.next().kind, TokenKind::End);
    EXPECT_EQ(t.next().kind, TokenKind::End);
    EXPECT_EQ(t.peek().describe(), "end of file");
}

TEST(Tokenizer, MissingFileIsMissingFileError) {
    EXPECT_THROW(Tokenizer::fromFile(testing::TempDir() + "/no/such/file.pbrt"), MissingFileError);
}

}  // namespace
}  // namespace viscache
