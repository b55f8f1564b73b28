#pragma once
// Tokens of the .rti language. Statements end at a newline; the lexer drops newlines
// inside unclosed ( or [ and after a trailing backslash, so the parser sees a
// Newline token only where a statement really ends.
#include <string>
#include <vector>

#include "dsl/source.hpp"

namespace rtigen::dsl {

enum class Tok {
  Ident, Number, String, Newline,
  LParen, RParen, LBracket, RBracket, Comma, Colon, Assign,
  Plus, Minus, Star, Slash, Caret, DotDot,
  Less, Greater, LessEq, GreaterEq,  // only in the condition of if()
  LBrace, RBrace,  // only in an integer set: control gear in {1..5}
  Eof,
};

struct Token {
  Tok kind = Tok::Eof;
  std::string text;     // identifier name, string contents, or the spelling
  double number = 0.0;  // Number
  SourceLoc loc;
};

// The whole file as tokens, ending in Newline, Eof. A malformed number (or one that
// overflows a double), an unterminated string or a stray character goes to `errors`
// (in the order of the text), and the rest of its line is dropped (the tokens before
// it stay, so the statement ends there).
std::vector<Token> lex(const SourceFile& file, std::vector<Error>& errors);

// "identifier", "')'", "end of line", ... for "expected X, found Y" messages.
std::string describe(const Token& t);
const char* tok_spelling(Tok k);

}  // namespace rtigen::dsl
