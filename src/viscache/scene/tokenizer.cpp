#include "viscache/scene/tokenizer.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

#include "viscache/util/text_file.h"

namespace viscache {

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

/// Characters that end a bare word or number.
bool isDelimiter(char c) { return isSpace(c) || c == '"' || c == '[' || c == ']' || c == '#'; }

}  // namespace

std::string Token::describe() const {
    switch (kind) {
        case TokenKind::End: return "end of file";
        case TokenKind::String: return "\"" + text + "\"";
        default: return "'" + text + "'";
    }
}

Tokenizer::Tokenizer(std::string text, std::string fileName)
    : m_text(std::move(text)), m_file(std::move(fileName)) {}

Tokenizer Tokenizer::fromFile(const std::string& path, const SourceLocation& includedFrom) {
    return Tokenizer(readTextFile(path, "pbrt file", &includedFrom), path);
}

void Tokenizer::advance() {
    if (m_text[m_pos] == '\n') {
        ++m_line;
        m_column = 1;
    } else {
        ++m_column;
    }
    ++m_pos;
}

const Token& Tokenizer::peek() {
    if (!m_hasPeeked) {
        m_peeked = scan();
        m_hasPeeked = true;
    }
    return m_peeked;
}

Token Tokenizer::next() {
    if (m_hasPeeked) {
        m_hasPeeked = false;
        return std::move(m_peeked);
    }
    return scan();
}

Token Tokenizer::scan() {
    // Skip whitespace and comments.
    while (m_pos < m_text.size()) {
        char c = m_text[m_pos];
        if (isSpace(c)) {
            advance();
        } else if (c == '#') {
            while (m_pos < m_text.size() && m_text[m_pos] != '\n') advance();
        } else {
            break;
        }
    }
    Token tok;
    tok.location = here();
    if (m_pos >= m_text.size()) {
        tok.kind = TokenKind::End;
        return tok;
    }
    char c = m_text[m_pos];
    if (c == '[' || c == ']') {
        tok.kind = c == '[' ? TokenKind::LeftBracket : TokenKind::RightBracket;
        tok.text = std::string(1, c);
        advance();
        return tok;
    }
    if (c == '"') {
        tok.kind = TokenKind::String;
        advance();
        while (true) {
            // pbrt strings never span lines; stopping at the newline points the error at the
            // string that lost its closing quote instead of somewhere far below.
            if (m_pos >= m_text.size() || m_text[m_pos] == '\n')
                throw Error(tok.location, "unterminated string");
            char s = m_text[m_pos];
            if (s == '"') {
                advance();
                return tok;
            }
            if (s == '\\') {
                SourceLocation escapeAt = here();
                advance();
                if (m_pos >= m_text.size() || m_text[m_pos] == '\n')
                    throw Error(tok.location, "unterminated string");
                char e = m_text[m_pos];
                switch (e) {
                    case 'n': tok.text += '\n'; break;
                    case 't': tok.text += '\t'; break;
                    case 'r': tok.text += '\r'; break;
                    case 'b': tok.text += '\b'; break;
                    case 'f': tok.text += '\f'; break;
                    case '\\': tok.text += '\\'; break;
                    case '"': tok.text += '"'; break;
                    case '\'': tok.text += '\''; break;
                    default:
                        throw Error(escapeAt, fmt::format("unknown escape sequence '\\{}' in string", e));
                }
                advance();
                continue;
            }
            tok.text += s;
            advance();
        }
    }
    // A bare word: a number when it starts like one, else an identifier.
    size_t start = m_pos;
    while (m_pos < m_text.size() && !isDelimiter(m_text[m_pos])) advance();
    tok.text = m_text.substr(start, m_pos - start);
    if ((c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.') {
        tok.kind = TokenKind::Number;
        const char* begin = tok.text.c_str();
        char* end = nullptr;
        tok.number = std::strtod(begin, &end);
        // Underflow to a denormal or zero is harmless; overflow to infinity is not.
        if (end != begin + tok.text.size() || !std::isfinite(tok.number))
            throw Error(tok.location, fmt::format("invalid number '{}'", tok.text));
        return tok;
    }
    tok.kind = TokenKind::Identifier;
    return tok;
}

}  // namespace viscache
