// The lexer (see lexer.hpp). Input is already validated UTF-8 without NUL bytes.
#include "dsl/lexer.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace rtigen::dsl {
namespace {

bool is_ident_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

class Lexer {
 public:
  Lexer(const SourceFile& f, std::vector<Error>& errors) : f_(f), s_(f.text), errors_(errors) {}

  std::vector<Token> run() {
    while (i_ < s_.size()) {
      try {
        step();
      } catch (Error& e) {
        errors_.push_back(std::move(e));
        depth_ = 0;  // the line's brackets are dropped with it
        while (i_ < s_.size() && peek() != '\n') bump();
      }
    }
    newline();
    push(Tok::Eof, "", loc());
    return std::move(out_);
  }

 private:
  SourceLoc loc() const { return {f_.path, line_, col_}; }
  char peek(std::size_t k = 0) const { return i_ + k < s_.size() ? s_[i_ + k] : '\0'; }

  // Advances over one code point, keeping line and column (in code points).
  void bump() {
    unsigned char c = static_cast<unsigned char>(s_[i_]);
    std::size_t n = c < 0x80 ? 1 : c < 0xE0 ? 2 : c < 0xF0 ? 3 : 4;
    i_ += n;
    if (c == '\n') { ++line_; col_ = 1; } else { ++col_; }
  }

  void push(Tok k, std::string text, SourceLoc l) {
    Token t;
    t.kind = k;
    t.text = std::move(text);
    t.loc = std::move(l);
    out_.push_back(std::move(t));
  }

  // One Newline token per statement end; none inside brackets or at the file start.
  void newline() {
    if (depth_ > 0 || out_.empty() || out_.back().kind == Tok::Newline) return;
    push(Tok::Newline, "", loc());
  }

  void step() {
    char c = peek();
    if (c == ' ' || c == '\t' || c == '\r') { bump(); return; }
    if (c == '#') { while (i_ < s_.size() && peek() != '\n') bump(); return; }
    if (c == '\n') { newline(); bump(); return; }
    if (c == '\\') { continuation(); return; }
    if (is_ident_start(c)) { ident(); return; }
    if (is_digit(c) || (c == '.' && is_digit(peek(1)))) { number(); return; }
    if (c == '"') { string(); return; }
    SourceLoc l = loc();
    Tok k;
    switch (c) {
      case '(': k = Tok::LParen; ++depth_; break;
      case '[': k = Tok::LBracket; ++depth_; break;
      case ')': k = Tok::RParen; if (depth_ > 0) --depth_; break;
      case ']': k = Tok::RBracket; if (depth_ > 0) --depth_; break;
      case '{': k = Tok::LBrace; break;
      case '}': k = Tok::RBrace; break;
      case ',': k = Tok::Comma; break;
      case ':': k = Tok::Colon; break;
      case '=': k = Tok::Assign; break;
      case '+': k = Tok::Plus; break;
      case '-': k = Tok::Minus; break;
      case '*': k = Tok::Star; break;
      case '/': k = Tok::Slash; break;
      case '^': k = Tok::Caret; break;
      case '<':
      case '>':
        if (peek(1) == '=') {
          bump();
          bump();
          push(c == '<' ? Tok::LessEq : Tok::GreaterEq, c == '<' ? "<=" : ">=", l);
          return;
        }
        k = c == '<' ? Tok::Less : Tok::Greater;
        break;
      case '.':
        if (peek(1) == '.') { bump(); bump(); push(Tok::DotDot, "..", l); return; }
        throw Error(l, "unexpected '.'");
      default: stray(l);
    }
    bump();
    push(k, std::string(1, c), l);
  }

  [[noreturn]] void stray(const SourceLoc& l) {
    unsigned char c = static_cast<unsigned char>(peek());
    if (c < 0x20 || c == 0x7F) {
      char buf[16];
      std::snprintf(buf, sizeof buf, "U+%04X", c);
      throw Error(l, std::string("unexpected control character ") + buf);
    }
    std::size_t n = c < 0x80 ? 1 : c < 0xE0 ? 2 : c < 0xF0 ? 3 : 4;
    std::string ch = s_.substr(i_, n);
    if (c >= 0x80)
      throw Error(l, "unexpected character '" + ch + "': names are ASCII letters, digits and '_'");
    if (c == ';') throw Error(l, "unexpected ';': statements end at the end of the line");
    throw Error(l, "unexpected character '" + ch + "'");
  }

  // A backslash continues the statement on the next line; only blanks or a comment
  // may follow it.
  void continuation() {
    SourceLoc l = loc();
    bump();
    while (peek() == ' ' || peek() == '\t' || peek() == '\r') bump();
    if (peek() == '#') while (i_ < s_.size() && peek() != '\n') bump();
    if (i_ < s_.size() && peek() != '\n')
      throw Error(l, "'\\' continues a line and must be the last thing on it");
    if (i_ < s_.size()) bump();
  }

  void ident() {
    SourceLoc l = loc();
    std::size_t start = i_;
    while (is_ident_start(peek()) || is_digit(peek())) bump();
    push(Tok::Ident, s_.substr(start, i_ - start), l);
  }

  // [digits][.digits][e[+-]digits]; "0..3" is 0, .., 3 (a '.' followed by '.' is not
  // part of the number).
  void number() {
    SourceLoc l = loc();
    std::size_t start = i_;
    while (is_digit(peek())) bump();
    if (peek() == '.' && peek(1) != '.') {
      bump();
      while (is_digit(peek())) bump();
    }
    if (peek() == 'e' || peek() == 'E') {
      std::size_t k = 1;
      if (peek(1) == '+' || peek(1) == '-') k = 2;
      if (!is_digit(peek(k))) throw Error(l, "malformed number: exponent has no digits");
      for (std::size_t j = 0; j < k; ++j) bump();
      while (is_digit(peek())) bump();
    }
    if (is_ident_start(peek()))
      throw Error(loc(), "unexpected '" + std::string(1, peek()) + "' after a number");
    std::string text = s_.substr(start, i_ - start);
    errno = 0;
    double v = std::strtod(text.c_str(), nullptr);
    if (std::isinf(v)) throw Error(l, "number " + text + " is out of range (it overflows a double)");
    if (errno == ERANGE && v == 0.0 && text.find_first_of("123456789") < text.find_first_of("eE"))
      throw Error(l, "number " + text + " is out of range (it underflows to zero)");
    push(Tok::Number, text, l);
    out_.back().number = v;
  }

  void string() {
    SourceLoc l = loc();
    bump();
    std::size_t start = i_;
    while (i_ < s_.size() && peek() != '"' && peek() != '\n') bump();
    if (peek() != '"') throw Error(l, "unterminated string: '\"' missing before the end of the line");
    std::string text = s_.substr(start, i_ - start);
    bump();
    push(Tok::String, text, l);
  }

  const SourceFile& f_;
  const std::string& s_;
  std::vector<Error>& errors_;
  std::size_t i_ = 0;
  int line_ = 1, col_ = 1;
  int depth_ = 0;  // open ( and [
  std::vector<Token> out_;
};

}  // namespace

std::vector<Token> lex(const SourceFile& file, std::vector<Error>& errors) {
  return Lexer(file, errors).run();
}

const char* tok_spelling(Tok k) {
  switch (k) {
    case Tok::Ident: return "a name";
    case Tok::Number: return "a number";
    case Tok::String: return "a string";
    case Tok::Newline: return "end of line";
    case Tok::LParen: return "'('";
    case Tok::RParen: return "')'";
    case Tok::LBracket: return "'['";
    case Tok::RBracket: return "']'";
    case Tok::Comma: return "','";
    case Tok::Colon: return "':'";
    case Tok::Assign: return "'='";
    case Tok::Plus: return "'+'";
    case Tok::Minus: return "'-'";
    case Tok::Star: return "'*'";
    case Tok::Slash: return "'/'";
    case Tok::Caret: return "'^'";
    case Tok::DotDot: return "'..'";
    case Tok::LBrace: return "'{'";
    case Tok::RBrace: return "'}'";
    case Tok::Less: return "'<'";
    case Tok::Greater: return "'>'";
    case Tok::LessEq: return "'<='";
    case Tok::GreaterEq: return "'>='";
    case Tok::Eof: return "end of file";
  }
  return "?";
}

std::string describe(const Token& t) {
  switch (t.kind) {
    case Tok::Ident: return "'" + t.text + "'";
    case Tok::Number: return "number " + t.text;
    case Tok::String: return "string \"" + t.text + "\"";
    default: return tok_spelling(t.kind);
  }
}

}  // namespace rtigen::dsl
