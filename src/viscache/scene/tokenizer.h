#pragma once
// Splits pbrt-v3 text into tokens, each with the file:line:column where it starts, so every
// later error can point at the exact spot (pbrt-v4's tokenizer does the same).

#include <string>
#include <string_view>

#include "viscache/util/error.h"

namespace viscache {

/// Kinds of pbrt tokens.
enum class TokenKind {
    Identifier,    ///< a directive name or a bare word (true/false)
    Number,        ///< integer or floating-point literal
    String,        ///< quoted string; Token::text holds it unquoted with escapes resolved
    LeftBracket,   ///< [
    RightBracket,  ///< ]
    End,           ///< end of input
};

/// One token and where it starts.
struct Token {
    TokenKind kind = TokenKind::End;
    std::string text;   ///< raw text (strings: the decoded contents)
    double number = 0;  ///< value of a Number token
    SourceLocation location;

    /// The token as an error message shows it: `"text"` for strings, `end of file` at the end.
    std::string describe() const;
};

/// Tokenizer over text held in memory. Comments (`#` to end of line) are skipped.
class Tokenizer {
public:
    /// Tokenizes `text`; `fileName` appears in token locations.
    Tokenizer(std::string text, std::string fileName);

    /// Reads the file at `path`. Throws MissingFileError (at `includedFrom`) when it is absent.
    static Tokenizer fromFile(const std::string& path, const SourceLocation& includedFrom = {});

    /// The next token (TokenKind::End forever at the end). Throws Error on malformed input:
    /// unterminated strings, unknown escapes, invalid numbers.
    Token next();
    /// The token that next() will return, without consuming it.
    const Token& peek();

    const std::string& fileName() const { return m_file; }

private:
    Token scan();
    SourceLocation here() const { return {m_file, m_line, m_column}; }
    void advance();

    std::string m_text;
    std::string m_file;
    size_t m_pos = 0;
    int m_line = 1;
    int m_column = 1;
    Token m_peeked;
    bool m_hasPeeked = false;
};

}  // namespace viscache
