// The parser (see parser.hpp and docs/dsl.md for the grammar).
#include "dsl/parser.hpp"

#include <filesystem>
#include <functional>
#include <set>
#include <vector>

#include "diagnostics/suggest.hpp"
#include "dsl/lexer.hpp"
#include "dsl/limits.hpp"

namespace rtigen::dsl {

bool is_keyword(const std::string& n) {
  static const std::set<std::string> kw = {"model", "end", "const", "state", "control",
                                           "param", "let", "der", "output", "independent",
                                           "def", "for", "include", "ocp", "mhe"};
  return kw.count(n) > 0;
}

namespace {

// What may start a statement in a block, and a block at the top level (for "did you
// mean").
const std::vector<std::string> kStatementWords = {"const", "state", "control", "param",
                                                  "let", "der", "output", "independent",
                                                  "def", "for", "include", "table", "external",
                                                  "end", "algebraic"};
const std::vector<std::string> kTopLevelWords = {"model", "ocp", "mhe", "include"};

}  // namespace

namespace {

using ast::Expr;
using ast::ExprPtr;
using ast::Stmt;

// State shared by the parsers of a file and of the files it includes.
struct Context {
  SourceSet& sources;
  diag::ErrorList& errors;
  bool unterminated = false;             // a block without 'end' was reported
  int depth = 0;                         // current nesting (all kinds together)
  std::vector<std::string> include_stack;  // canonical paths, outermost first
};

std::string canonical(const std::string& path) {
  std::error_code ec;
  auto p = std::filesystem::weakly_canonical(path, ec);
  return ec ? std::filesystem::path(path).lexically_normal().string() : p.string();
}

class DepthGuard {
 public:
  DepthGuard(Context& c, const SourceLoc& loc) : c_(c) {
    if (++c_.depth > limits::kMaxNesting) {
      --c_.depth;
      throw Error(loc, "nesting is too deep (the limit is 200 levels of parentheses, calls, "
                       "loops and includes)");
    }
  }
  ~DepthGuard() { --c_.depth; }
  DepthGuard(const DepthGuard&) = delete;
  DepthGuard& operator=(const DepthGuard&) = delete;

 private:
  Context& c_;
};

class Parser {
 public:
  Parser(Context& ctx, const SourceFile& f) : ctx_(ctx), toks_(lex(f, lex_errors_)), file_(f) {}

  void top_level(ast::File& out) {
    for (;;) {
      skip_newlines();
      if (at(Tok::Eof)) return;
      const Token& t = cur();
      bool ok = recover([&] {
        if (is_kw("model")) out.blocks.push_back(model_block());
        else if (is_kw("include")) include([&](Parser& p) { p.top_level(out); });
        else if (is_kw("ocp") || is_kw("mhe"))
          out.blocks.push_back(ocp_block());
        else if (t.kind == Tok::Ident && !is_keyword(t.text))
          throw Error(t.loc, "expected 'model' at the top level, found '" + t.text + "'" +
                                 (diag::nearest(t.text, kTopLevelWords).empty()
                                      ? " (statements belong inside a model ... end block)"
                                      : diag::did_you_mean(t.text, kTopLevelWords)));
        else
          throw Error(t.loc, "expected 'model' at the top level, found " + describe(t));
      });
      // Lines up to the next block are the rest of the broken one (or more strays).
      if (!ok)
        while (!at(Tok::Eof) && !(at(Tok::Ident) && is_top_level_word(cur().text))) skip_line();
    }
  }

  // Statements up to the end of the file (an include inside a block or loop).
  void stmts_to_eof(std::vector<Stmt>& out) { stmts(out, nullptr); }

 private:
  // --- token helpers --------------------------------------------------------------
  const Token& cur() const { return toks_[pos_]; }
  bool at(Tok k) const { return cur().kind == k; }
  bool peek_is_assign() const { return pos_ + 1 < toks_.size() && toks_[pos_ + 1].kind == Tok::Assign; }
  bool is_kw(const char* k) const { return at(Tok::Ident) && cur().text == k; }
  const Token& next() { const Token& t = toks_[pos_]; if (pos_ + 1 < toks_.size()) ++pos_; return t; }
  void skip_newlines() { while (at(Tok::Newline)) next(); }
  // Past the next end of line: where parsing resumes after an error.
  void skip_line() {
    while (!at(Tok::Newline) && !at(Tok::Eof)) next();
    if (at(Tok::Newline)) next();
  }
  static bool is_top_level_word(const std::string& w) {
    for (const std::string& k : kTopLevelWords)
      if (w == k) return true;
    return false;
  }

  // Runs `parse`; after an error in it, the error is reported and parsing resumes on
  // the next line (the line after the one `parse` started on, unless the error came
  // after that line's end was read: a missing include file, say). False after an error.
  template <class Parse>
  bool recover(Parse parse) {
    const std::size_t start = pos_;
    try {
      parse();
      return true;
    } catch (Error& e) {
      report(std::move(e));
      if (!(pos_ > start && toks_[pos_ - 1].kind == Tok::Newline)) skip_line();
      return false;
    }
  }

  // Keeps an error, after the lexer's errors that come before it in the file (so that
  // the report follows the text), unless its line has one already (the second is then
  // most likely a consequence of the first, e.g. of the characters the lexer dropped).
  void report(Error e) {
    flush_lex_errors(&e.loc);
    if (!ctx_.errors.on_line(e.loc)) ctx_.errors.add(std::move(e));
  }
  // The lexer's errors before `loc` (all of them if null).
  void flush_lex_errors(const SourceLoc* loc) {
    auto before = [&](const SourceLoc& a) {
      return !loc || (a.file == loc->file && (a.line < loc->line || (a.line == loc->line && a.col < loc->col)));
    };
    for (; lex_next_ < lex_errors_.size() && before(lex_errors_[lex_next_].loc); ++lex_next_)
      if (!ctx_.errors.on_line(lex_errors_[lex_next_].loc)) ctx_.errors.add(lex_errors_[lex_next_]);
  }
  // A block that reaches the end of the file (after the file's other errors): reported
  // once, since the blocks around it have lost their 'end' to it.
  void unterminated(const SourceLoc& loc, const std::string& message) {
    flush_lex_errors(nullptr);
    if (!ctx_.unterminated) report(Error(loc, message));
    ctx_.unterminated = true;
  }

 public:
  // At the end of the file: the lexer's errors that no parser error came after.
  void finish() { flush_lex_errors(nullptr); }

 private:

  const Token& expect(Tok k, const std::string& what) {
    if (!at(k)) throw Error(cur().loc, "expected " + what + ", found " + describe(cur()));
    return next();
  }

  void expect_eol(const char* after) {
    if (at(Tok::Newline) || at(Tok::Eof)) { if (at(Tok::Newline)) next(); return; }
    throw Error(cur().loc, std::string("expected end of line after ") + after + ", found " +
                               describe(cur()));
  }

  // A name being defined: an identifier that is not a keyword.
  const Token& name(const char* what) {
    if (at(Tok::Ident) && is_keyword(cur().text))
      throw Error(cur().loc, "'" + cur().text + "' is a keyword and cannot be used as " + what);
    return expect(Tok::Ident, what);
  }

  // --- blocks and includes ---------------------------------------------------------
  ast::Block model_block() {
    ast::Block b;
    b.kind = ast::Block::Kind::Model;
    b.loc = next().loc;
    recover([&] {
      const Token& n = name("a model name");
      b.name = n.text;
      b.name_loc = n.loc;
      expect_eol("the model name");
    });
    if (!stmts(b.stmts, &b.loc)) unterminated(b.loc, "model '" + b.name + "' has no matching 'end'");
    return b;
  }

  // `ocp NAME of MODEL` / `mhe NAME of MODEL`, then statements of words and
  // expressions until `end`.
  ast::Block ocp_block() {
    ast::Block b;
    const Token& kw = next();
    b.kind = kw.text == "ocp" ? ast::Block::Kind::Ocp : ast::Block::Kind::Mhe;
    b.loc = kw.loc;
    const std::string kind = kw.text;
    recover([&] {
      const Token& n = name("a problem name");
      b.name = n.text;
      b.name_loc = n.loc;
      if (!(at(Tok::Ident) && cur().text == "of"))
        throw Error(cur().loc, "expected 'of MODEL' after the " + kind + " name, found " +
                                   describe(cur()));
      next();
      const Token& m = expect(Tok::Ident, "the name of a model");
      b.of = m.text;
      b.of_loc = m.loc;
      expect_eol("the model name");
    });
    for (;;) {
      skip_newlines();
      if (at(Tok::Eof)) {
        unterminated(b.loc, kind + " '" + b.name + "' has no matching 'end'");
        return b;
      }
      if (is_kw("end")) {
        next();
        recover([&] { expect_eol("'end'"); });
        return b;
      }
      recover([&] { b.ocp_stmts.push_back(ocp_stmt(kind)); });
    }
  }

  // One statement of an ocp or mhe block: its keyword, then words and expressions.
  ast::OcpStmt ocp_stmt(const std::string& kind) {
    const Token& k = expect(Tok::Ident, "an " + kind + " statement");
    ast::OcpStmt st;
    st.keyword = k.text;
    st.loc = k.loc;
    bool bound = st.keyword == "bound";
    if (st.keyword == "terminal" && at(Tok::Ident) && cur().text == "bound") {
      ast::OcpItem item;  // `terminal bound ...`: the word, then a bound's syntax
      item.loc = cur().loc;
      item.word = next().text;
      st.items.push_back(std::move(item));
      bound = true;
    }
    if (st.keyword == "minimize" && at(Tok::Ident) && cur().text == "terminal") {
      ast::OcpItem item;  // `minimize terminal [linear] E`: a word there, not a name
      item.loc = cur().loc;
      item.word = next().text;
      st.items.push_back(std::move(item));
    }
    if (bound && at(Tok::Ident) && pos_ + 1 < toks_.size() && toks_[pos_ + 1].kind == Tok::Colon) {
      st.label = next().text;  // `bound obstacle: ey in [...]`
      next();
    }
    while (!at(Tok::Newline) && !at(Tok::Eof)) {
      ast::OcpItem item;
      item.loc = cur().loc;
      if (at(Tok::Ident) && is_ocp_word(cur().text)) {
        item.word = next().text;
      } else {
        item.expr = expr();
      }
      st.items.push_back(std::move(item));
    }
    return st;
  }


  // Words of ocp/mhe statements; anything else is parsed as an expression.
  static bool is_ocp_word(const std::string& w) {
    static const char* const words[] = {"intervals", "over", "steps", "newton", "weight", "at",
                                        "soft", "l1", "l2", "backoff", "relax", "in", "lsq", "sigma",
                                        "prior", "process", "rho", "ref", "linear", "max_iterations"};
    for (const char* x : words)
      if (w == x) return true;
    return false;
  }

  // Statements until `end` (returns true, `end` consumed) or end of file (returns
  // false). `opener` null: no `end` may appear (a whole included file).
  // After an error in a statement, parsing resumes on the next line; a `for` whose
  // header is broken still has its body and `end` parsed (and dropped), so that `end`
  // does not close the block around it.
  bool stmts(std::vector<Stmt>& out, const SourceLoc* opener) {
    for (;;) {
      skip_newlines();
      if (at(Tok::Eof)) return false;
      if (is_kw("end")) {
        if (!opener) {
          report(Error(cur().loc, "'end' without a matching 'model' or 'for' in this file "
                                  "(a block must begin and end in the same file)"));
          skip_line();
          continue;
        }
        next();
        recover([&] { expect_eol("'end'"); });  // (the 'end' is taken either way)
        return true;
      }
      const Token first = cur();
      bool ok = recover([&] {
        if (is_kw("include")) include([&](Parser& p) { p.stmts_to_eof(out); });
        else out.push_back(stmt());
      });
      std::vector<Stmt> body;
      if (!ok && first.kind == Tok::Ident && first.text == "for" && !at(Tok::Eof)) stmts(body, &first.loc);
    }
  }

  void include(const std::function<void(Parser&)>& body) {
    SourceLoc kw = next().loc;
    const Token& s = expect(Tok::String, "a file name in double quotes after 'include'");
    SourceLoc sloc = s.loc;
    std::string given = s.text;
    expect_eol("the included file name");
    namespace fs = std::filesystem;
    fs::path p(given);
    if (p.is_relative()) p = fs::path(file_.path).parent_path() / p;
    std::string path = p.lexically_normal().string();
    std::string canon = canonical(path);
    for (const std::string& open : ctx_.include_stack)
      if (open == canon) throw Error(sloc, "include cycle: '" + given + "' is already being included");
    if (static_cast<int>(ctx_.include_stack.size()) > limits::kMaxIncludeDepth)
      throw Error(kw, "includes are nested too deeply (the limit is 64 levels)");
    DepthGuard guard(ctx_, kw);
    const SourceFile& f = ctx_.sources.load(path, sloc);
    ctx_.include_stack.push_back(canon);
    Parser sub(ctx_, f);
    body(sub);
    sub.finish();
    if (!sub.at(Tok::Eof)) throw Error(sub.cur().loc, "unexpected " + describe(sub.cur()));
    ctx_.include_stack.pop_back();
  }

  // --- statements --------------------------------------------------------------------
  Stmt stmt() {
    const Token& t = cur();
    Stmt s;
    s.loc = t.loc;
    if (t.kind == Tok::Number && t.number == 0 && peek_is_assign()) {  // `0 = g`: a DAE residual
      next();
      next();
      s.kind = Stmt::Kind::Residual;
      s.bindings.push_back({ast::Target{"", nullptr, s.loc}, expr()});
      expect_eol("an algebraic equation");
      return s;
    }
    if (t.kind != Tok::Ident) throw Error(t.loc, "expected a statement, found " + describe(t));
    const std::string kw = t.text;
    if (kw == "const" || kw == "let") {
      next();
      s.kind = kw == "const" ? Stmt::Kind::Const : Stmt::Kind::Let;
      do s.bindings.push_back(binding()); while (at(Tok::Comma) && (next(), true));
      expect_eol(kw == "const" ? "a const definition" : "a let definition");
    } else if (kw == "state" || kw == "control" || kw == "param" || kw == "algebraic") {
      next();  // (`algebraic` is not reserved: only a statement's first word)
      s.kind = kw == "state" ? Stmt::Kind::State : kw == "control" ? Stmt::Kind::Control
               : kw == "param" ? Stmt::Kind::Param : Stmt::Kind::Algebraic;
      // each item may carry its declared range: `param mu in [0.05, 1.5]` (the value, an
      // expression, is checked in elaboration)
      do {
        ast::Binding b{target(), nullptr};
        if (at(Tok::Ident) && cur().text == "in") {
          next();
          if (at(Tok::LBrace)) integer_set(b);
          else b.value = expr();
        }
        if (at(Tok::Ident) && cur().text == "convexify") {
          b.convexify_loc = next().loc;
          if (at(Tok::Ident) && cur().text == "dwell") {
            next();
            b.dwell = expr();
          }
        }
        s.bindings.push_back(std::move(b));
      } while (at(Tok::Comma) && (next(), true));
      expect_eol("a declaration");
    } else if (kw == "der" || kw == "output") {
      next();
      s.kind = kw == "der" ? Stmt::Kind::Der : Stmt::Kind::Output;
      s.bindings.push_back(binding());
      expect_eol(kw == "der" ? "a der equation" : "an output");
    } else if (kw == "precision") {  // not reserved: only a statement's first word
      next();
      s.kind = Stmt::Kind::Precision;
      const Token& n = name("'single' or 'double'");
      s.bindings.push_back({ast::Target{n.text, nullptr, n.loc}, nullptr});
      expect_eol("the precision");
    } else if (kw == "independent") {
      next();
      s.kind = Stmt::Kind::Independent;
      const Token& n = name("the name of the independent variable");
      ast::Target tg{n.text, nullptr, n.loc};
      if (at(Tok::Newline)) {  // `independent t`: names time, the model is not reparametrised
        s.bindings.push_back({std::move(tg), nullptr});
        expect_eol("the independent variable");
        return s;
      }
      if (!(at(Tok::Ident) && cur().text == "rate"))
        throw Error(cur().loc, "expected 'rate' or the end of the line after 'independent " +
                                   tg.name + "', found " + describe(cur()));
      next();
      s.bindings.push_back({std::move(tg), expr()});
      expect_eol("the rate");
    } else if (kw == "table") {  // not reserved: only a statement's first word
      next();
      table(s);
    } else if (kw == "external") {  // not reserved either
      next();
      external(s);
    } else if (kw == "def") {
      next();
      s.kind = Stmt::Kind::Def;
      const Token& n = name("a function name");
      ast::Target tg{n.text, nullptr, n.loc};
      expect(Tok::LParen, "'(' after the function name");
      if (!at(Tok::RParen)) {
        do {
          const Token& p = name("a parameter name");
          s.params.push_back({p.text, nullptr, p.loc});
        } while (at(Tok::Comma) && (next(), true));
      }
      expect(Tok::RParen, "')' or ',' in the parameter list");
      expect(Tok::Assign, "'=' after the parameter list");
      s.bindings.push_back({std::move(tg), expr()});
      expect_eol("a function definition");
    } else if (kw == "for") {
      next();
      s.kind = Stmt::Kind::For;
      const Token& v = name("a loop variable");
      s.bindings.push_back({{v.text, nullptr, v.loc}, nullptr});
      if (!(at(Tok::Ident) && cur().text == "in"))
        throw Error(cur().loc, "expected 'in' after the loop variable, found " + describe(cur()));
      next();
      s.lo = expr();
      expect(Tok::DotDot, "'..' in the loop range (for i in 0..n-1)");
      s.hi = expr();
      expect_eol("the loop range");
      DepthGuard guard(ctx_, s.loc);
      if (!stmts(s.body, &s.loc)) unterminated(s.loc, "'for' loop has no matching 'end'");
    } else if (kw == "model") {
      throw Error(t.loc, "'model' inside a block: is an 'end' missing?");
    } else if (kw == "ocp" || kw == "mhe") {
      throw Error(t.loc, "'" + kw + "' inside a block: is an 'end' missing?");
    } else {
      throw Error(t.loc, "expected a statement (const, state, control, param, algebraic, let, der, "
                         "output, independent, table, external, def, for, include or 0 = ...), found '" + kw + "'" +
                         diag::did_you_mean(kw, kStatementWords));
    }
    return s;
  }

  // external NAME(ARG, ...) -> N from "file.c"
  void external(Stmt& s) {
    s.kind = Stmt::Kind::External;
    const Token& n = name("an external function's name");
    s.bindings.push_back({ast::Target{n.text, nullptr, n.loc}, nullptr});
    expect(Tok::LParen, "'(' after the external function's name");
    do {
      const Token& a = name("an argument's name");
      s.params.push_back({a.text, nullptr, a.loc});
    } while (at(Tok::Comma) && (next(), true));
    expect(Tok::RParen, "')' or ',' in the argument list");
    expect(Tok::Minus, "'->' and the number of outputs after the arguments");
    expect(Tok::Greater, "'->' and the number of outputs after the arguments");
    s.lo = expr();
    if (!(at(Tok::Ident) && cur().text == "from"))
      throw Error(cur().loc, "expected 'from \"file.c\"' after the number of outputs, found " +
                                 describe(cur()));
    next();
    const Token& f = expect(Tok::String, "the C file's name in double quotes after 'from'");
    s.file_loc = f.loc;
    std::filesystem::path p(f.text);
    if (p.is_relative()) p = std::filesystem::path(file_.path).parent_path() / p;
    s.file = p.lexically_normal().string();
    expect_eol("an external declaration");
  }

  // table NAME(ARG) = METHOD ([x0, ...] [v0, ...] | from "file.csv") {OPTION}
  void table(Stmt& s) {
    s.kind = Stmt::Kind::Table;
    const Token& n = name("a table name");
    s.bindings.push_back({ast::Target{n.text, nullptr, n.loc}, nullptr});
    expect(Tok::LParen, "'(' after the table name");
    const Token& a = name("the name of the table's argument");
    s.params.push_back({a.text, nullptr, a.loc});
    expect(Tok::RParen, "')' after the table's argument");
    expect(Tok::Assign, "'=' after " + n.text + "(" + a.text + ")");
    const Token& m = name("'linear' or 'cubic'");
    s.params.push_back({m.text, nullptr, m.loc});
    if (at(Tok::Ident) && cur().text == "from") {
      next();
      const Token& f = expect(Tok::String, "a CSV file name in double quotes after 'from'");
      s.file_loc = f.loc;
      std::filesystem::path p(f.text);
      if (p.is_relative()) p = std::filesystem::path(file_.path).parent_path() / p;
      s.file = p.lexically_normal().string();
    } else {
      if (!at(Tok::LBracket))
        throw Error(cur().loc, "expected the breakpoints [x0, x1, ...] or 'from \"file.csv\"', "
                               "found " + describe(cur()));
      s.lo = expr();
      if (!at(Tok::LBracket))
        throw Error(cur().loc, "expected the values [v0, v1, ...], found " + describe(cur()));
      s.hi = expr();
    }
    while (at(Tok::Ident)) {
      const Token& o = next();
      s.params.push_back({o.text, nullptr, o.loc});
    }
    expect_eol("a table");
  }

  ast::Target target() {
    const Token& n = name("a name");
    ast::Target t{n.text, nullptr, n.loc};
    if (at(Tok::LBracket)) {
      next();
      t.index = expr();
      expect(Tok::RBracket, "']'");
    }
    return t;
  }

  // `{lo..hi}` of an integer control (its meaning is checked in elaboration).
  void integer_set(ast::Binding& b) {
    b.set_loc = next().loc;
    b.set_lo = expr();
    expect(Tok::DotDot, "'..' in the integer set {lo..hi}");
    b.set_hi = expr();
    expect(Tok::RBrace, "'}' closing the integer set {lo..hi}");
  }

  ast::Binding binding() {
    ast::Binding b{target(), nullptr};
    expect(Tok::Assign, "'=' after '" + b.target.name + "'");
    b.value = expr();
    return b;
  }

  // --- expressions ---------------------------------------------------------------------
  static ExprPtr make(Expr::Kind k, const SourceLoc& loc) {
    auto e = std::make_unique<Expr>();
    e->kind = k;
    e->loc = loc;
    return e;
  }
  static ExprPtr binary(char op, const SourceLoc& loc, ExprPtr a, ExprPtr b) {
    ExprPtr e = make(Expr::Kind::Binary, loc);
    e->op = op;
    e->args.push_back(std::move(a));
    e->args.push_back(std::move(b));
    return e;
  }

  // expr := term { (+|-) term }
  ExprPtr expr() {
    DepthGuard guard(ctx_, cur().loc);
    ExprPtr e = term();
    while (at(Tok::Plus) || at(Tok::Minus)) {
      const Token& op = next();
      e = binary(op.text[0], op.loc, std::move(e), term());
    }
    return e;
  }

  // argument := expr [ (<|>|<=|>=) expr ]: a comparison, which elaboration allows
  // only as the condition of if(cond, a, b). Binary ops '<', '>', 'l' (<=), 'g' (>=).
  ExprPtr argument() {
    ExprPtr e = expr();
    if (at(Tok::Less) || at(Tok::Greater) || at(Tok::LessEq) || at(Tok::GreaterEq)) {
      const Token& op = next();
      const char c = op.kind == Tok::Less ? '<' : op.kind == Tok::Greater ? '>'
                   : op.kind == Tok::LessEq ? 'l' : 'g';
      e = binary(c, op.loc, std::move(e), expr());
    }
    return e;
  }

  // term := unary { (*|/) unary }
  ExprPtr term() {
    ExprPtr e = unary();
    while (at(Tok::Star) || at(Tok::Slash)) {
      const Token& op = next();
      e = binary(op.text[0], op.loc, std::move(e), unary());
    }
    return e;
  }

  // unary := (-|+) unary | power. Unary minus binds looser than ^: -x^2 = -(x^2).
  ExprPtr unary() {
    if (at(Tok::Minus) || at(Tok::Plus)) {
      const Token& op = next();
      DepthGuard guard(ctx_, op.loc);
      ExprPtr a = unary();
      if (op.kind == Tok::Plus) return a;
      ExprPtr e = make(Expr::Kind::Neg, op.loc);
      e->args.push_back(std::move(a));
      return e;
    }
    return power();
  }

  // power := primary [ ^ unary ]: right associative, and the exponent may be negated
  // (x^-2).
  ExprPtr power() {
    ExprPtr base = primary();
    if (!at(Tok::Caret)) return base;
    const Token& op = next();
    DepthGuard guard(ctx_, op.loc);
    return binary('^', op.loc, std::move(base), unary());
  }

  ExprPtr primary() {
    const Token& t = cur();
    switch (t.kind) {
      case Tok::Number: {
        ExprPtr e = make(Expr::Kind::Number, t.loc);
        e->number = t.number;
        next();
        return e;
      }
      case Tok::LParen: {
        next();
        ExprPtr e = expr();
        expect(Tok::RParen, "')'");
        return e;
      }
      case Tok::LBracket: {
        ExprPtr e = make(Expr::Kind::Vector, t.loc);
        next();
        if (at(Tok::RBracket)) throw Error(cur().loc, "empty vector literal: a vector has at least one element");
        do e->args.push_back(expr()); while (at(Tok::Comma) && (next(), true));
        expect(Tok::RBracket, "']' or ',' in the vector literal");
        return e;
      }
      case Tok::Ident: {
        if (is_keyword(t.text))
          throw Error(t.loc, "unexpected keyword '" + t.text + "' in an expression");
        next();
        if (at(Tok::LParen)) {
          ExprPtr e = make(Expr::Kind::Call, t.loc);
          e->name = t.text;
          next();
          if (!at(Tok::RParen))
            do e->args.push_back(argument()); while (at(Tok::Comma) && (next(), true));
          expect(Tok::RParen, "')' or ',' in the argument list of " + t.text + "()");
          return e;
        }
        if (at(Tok::LBracket)) {
          ExprPtr e = make(Expr::Kind::Index, t.loc);
          e->name = t.text;
          next();
          e->args.push_back(expr());
          expect(Tok::RBracket, "']' after the index");
          return e;
        }
        ExprPtr e = make(Expr::Kind::Name, t.loc);
        e->name = t.text;
        return e;
      }
      default:
        throw Error(t.loc, "expected an expression, found " + describe(t));
    }
  }

  Context& ctx_;
  std::vector<Error> lex_errors_;  // (before toks_: the lexer fills it)
  std::size_t lex_next_ = 0;       // the first not yet reported
  std::vector<Token> toks_;
  const SourceFile& file_;
  std::size_t pos_ = 0;
};

}  // namespace

ast::File parse_source(SourceSet& sources, const SourceFile& file, diag::ErrorList& errors) {
  Context ctx{sources, errors, false, 0, {canonical(file.path)}};
  ast::File out;
  Parser parser(ctx, file);
  parser.top_level(out);
  parser.finish();
  return out;
}

}  // namespace rtigen::dsl
