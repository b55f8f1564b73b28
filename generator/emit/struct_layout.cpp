#include "emit/struct_layout.hpp"

#include <cctype>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>

namespace rtigen::emit {

namespace {

using Tokens = std::vector<std::string>;

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error("struct layout: " + what); }

// The text without comments, its continued lines joined, as lines.
std::vector<std::string> logical_lines(std::string_view text) {
  std::string s;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text.compare(i, 2, "/*") == 0) {
      size_t e = text.find("*/", i + 2);
      if (e == std::string_view::npos) fail("unterminated comment");
      s += ' ';
      i = e + 1;
    } else if (text.compare(i, 2, "//") == 0) {
      while (i < text.size() && text[i] != '\n') ++i;
      --i;
    } else if (text[i] == '"' || text[i] == '\'') {  // literals, which may hold /*
      const char q = text[i];
      s += text[i++];
      while (i < text.size() && text[i] != q && text[i] != '\n') {
        if (text[i] == '\\' && i + 1 < text.size()) s += text[i++];
        s += text[i++];
      }
      if (i < text.size()) s += text[i];
    } else if (text.compare(i, 2, "\\\n") == 0) {
      ++i;
    } else {
      s += text[i];
    }
  }
  std::vector<std::string> lines;
  size_t b = 0;
  for (size_t e; (e = s.find('\n', b)) != std::string::npos; b = e + 1) lines.push_back(s.substr(b, e - b));
  lines.push_back(s.substr(b));
  return lines;
}

bool ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

Tokens tokenize(const std::string& s) {
  static const char* const multi[] = {"<<=", ">>=", "...", "<<", ">>", "<=", ">=", "==", "!=", "&&",
                                      "||", "->", "++", "--", "+=", "-=", "*=", "/=", "##"};
  Tokens t;
  for (size_t i = 0; i < s.size();) {
    const char c = s[i];
    size_t j = i + 1;
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (ident_start(c)) {
      while (j < s.size() && ident_char(s[j])) ++j;
    } else if (std::isdigit(static_cast<unsigned char>(c)) || (c == '.' && j < s.size() && std::isdigit(static_cast<unsigned char>(s[j])))) {
      while (j < s.size() && (ident_char(s[j]) || s[j] == '.' ||
                              ((s[j] == '+' || s[j] == '-') && (s[j - 1] == 'e' || s[j - 1] == 'E'))))
        ++j;
    } else if (c == '"' || c == '\'') {
      while (j < s.size() && s[j] != c) j += s[j] == '\\' ? 2 : 1;
      j = std::min(j + 1, s.size());
    } else {
      for (const char* m : multi)
        if (s.compare(i, std::char_traits<char>::length(m), m) == 0) {
          j = i + std::char_traits<char>::length(m);
          break;
        }
    }
    t.push_back(s.substr(i, j - i));
    i = j;
  }
  return t;
}

struct Macro {
  bool function = false;
  std::vector<std::string> params;
  Tokens body;
};

// The preprocessor: the active lines' tokens, macros expanded.
class Preprocessor {
 public:
  explicit Preprocessor(const std::vector<std::string>& defines) {
    for (const std::string& d : defines) macros_[d] = Macro{false, {}, {"1"}};
  }

  Tokens run(std::string_view text) {
    Tokens out;
    // per open #if: whether its branch is active, whether a branch was taken
    std::vector<std::pair<bool, bool>> stack;
    auto active = [&] { return stack.empty() || stack.back().first; };
    auto parent_active = [&] { return stack.size() < 2 || stack[stack.size() - 2].first; };
    for (const std::string& line : logical_lines(text)) {
      Tokens t = tokenize(line);
      if (t.empty()) continue;
      if (t[0] != "#") {
        if (active()) {
          Tokens e = expand(t, {});
          out.insert(out.end(), e.begin(), e.end());
        }
        continue;
      }
      const std::string d = t.size() > 1 ? t[1] : "";
      const Tokens rest(t.begin() + std::min<size_t>(2, t.size()), t.end());
      if (d == "ifdef" || d == "ifndef") {
        const bool on = active() && (macros_.count(rest.at(0)) > 0) == (d == "ifdef");
        stack.push_back({on, on});
      } else if (d == "if") {
        const bool on = active() && condition(rest);
        stack.push_back({on, on});
      } else if (d == "elif" || d == "else") {
        if (stack.empty()) fail("#" + d + " without #if");
        const bool on = parent_active() && !stack.back().second && (d == "else" || condition(rest));
        stack.back().first = on;
        stack.back().second = stack.back().second || on;
      } else if (d == "endif") {
        if (stack.empty()) fail("#endif without #if");
        stack.pop_back();
      } else if (!active()) {
      } else if (d == "define") {
        define(line);
      } else if (d == "undef") {
        macros_.erase(rest.at(0));
      }  // #include, #pragma, #error of an active branch: nothing to lay out
    }
    return out;
  }

 private:
  void define(const std::string& line) {
    // "# define NAME(" (no space before the parenthesis) is a function-like macro
    size_t i = line.find("define") + 6;
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    size_t j = i;
    while (j < line.size() && ident_char(line[j])) ++j;
    Macro m;
    const std::string name = line.substr(i, j - i);
    if (j < line.size() && line[j] == '(') {
      m.function = true;
      const size_t close = line.find(')', j);
      if (close == std::string::npos) fail("macro " + name + " without ')'");
      for (const std::string& p : tokenize(line.substr(j + 1, close - j - 1)))
        if (p != ",") m.params.push_back(p);
      j = close + 1;
    }
    m.body = tokenize(line.substr(j));
    macros_[name] = m;
  }

  bool condition(const Tokens& t) {
    Tokens r;  // defined X / defined(X) first, then the expansion
    for (size_t i = 0; i < t.size(); ++i) {
      if (t[i] != "defined") {
        r.push_back(t[i]);
        continue;
      }
      const bool paren = i + 1 < t.size() && t[i + 1] == "(";
      const std::string& name = t.at(i + (paren ? 2 : 1));
      r.push_back(macros_.count(name) ? "1" : "0");
      i += paren ? 3 : 1;
    }
    Tokens e = expand(r, {});
    for (std::string& s : e)
      if (ident_start(s[0])) s = "0";  // an unknown name is 0 in #if
    return evaluate(e, nullptr) != 0;
  }

 public:
  Tokens expand(const Tokens& t, const std::set<std::string>& hidden) const {
    Tokens out;
    for (size_t i = 0; i < t.size(); ++i) {
      auto it = macros_.find(t[i]);
      if (it == macros_.end() || hidden.count(t[i]) ||
          (it->second.function && (i + 1 >= t.size() || t[i + 1] != "("))) {
        out.push_back(t[i]);
        continue;
      }
      const Macro& m = it->second;
      std::set<std::string> h = hidden;
      h.insert(t[i]);
      Tokens body = m.body;
      if (m.function) {
        std::vector<Tokens> args(1);
        int depth = 0;
        size_t k = i + 2;
        for (; k < t.size(); ++k) {
          if (t[k] == "(") ++depth;
          if (t[k] == ")" && depth-- == 0) break;
          if (t[k] == "," && depth == 0)
            args.emplace_back();
          else
            args.back().push_back(t[k]);
        }
        if (k >= t.size()) fail("unterminated call of macro " + t[i]);
        if (m.params.empty() && args.size() == 1 && args[0].empty()) args.clear();
        if (args.size() != m.params.size()) fail("macro " + t[i] + ": wrong number of arguments");
        body.clear();
        for (const std::string& b : m.body) {
          size_t p = 0;
          while (p < m.params.size() && m.params[p] != b) ++p;
          if (p == m.params.size()) {
            body.push_back(b);
          } else {
            Tokens a = expand(args[p], hidden);
            body.insert(body.end(), a.begin(), a.end());
          }
        }
        i = k;
      }
      Tokens e = expand(body, h);
      out.insert(out.end(), e.begin(), e.end());
    }
    return out;
  }

  // An integer constant expression; sizeof_type gives sizeof(type) (nullptr: none).
  static long long evaluate(const Tokens& t, const std::function<long long(const Tokens&)>* sizeof_type) {
    size_t pos = 0;
    auto peek = [&](const char* s) { return pos < t.size() && t[pos] == s; };
    std::function<long long(int)> binary;
    std::function<long long()> unary = [&]() -> long long {
      if (pos >= t.size()) fail("expression ends early");
      const std::string tok = t[pos++];
      if (tok == "-") return -unary();
      if (tok == "+") return unary();
      if (tok == "!") return !unary();
      if (tok == "~") return ~unary();
      if (tok == "sizeof" || tok == "(") {
        if (tok == "sizeof" && !peek("(")) fail("sizeof without parentheses");
        if (tok == "sizeof") ++pos;
        const size_t open = pos;
        int depth = 0;
        for (; pos < t.size() && !(t[pos] == ")" && depth == 0); ++pos)
          depth += t[pos] == "(" ? 1 : t[pos] == ")" ? -1 : 0;
        if (pos >= t.size()) fail("missing ')'");
        const Tokens inner(t.begin() + open, t.begin() + pos);
        ++pos;
        if (tok == "sizeof") {
          if (!sizeof_type) fail("sizeof here");
          return (*sizeof_type)(inner);
        }
        return evaluate(inner, sizeof_type);
      }
      if (std::isdigit(static_cast<unsigned char>(tok[0]))) {
        if (tok.find_first_of(".eE") != std::string::npos && tok.rfind("0x", 0) != 0) fail("not an integer: " + tok);
        return std::stoll(tok, nullptr, 0);
      }
      fail("not a constant: " + tok);
    };
    static const std::vector<std::vector<std::string>> levels = {
        {"||"}, {"&&"}, {"|"}, {"^"}, {"&"}, {"==", "!="}, {"<", ">", "<=", ">="}, {"<<", ">>"}, {"+", "-"}, {"*", "/", "%"}};
    binary = [&](int level) -> long long {
      if (level == static_cast<int>(levels.size())) return unary();
      long long a = binary(level + 1);
      for (;;) {
        std::string op;
        for (const std::string& o : levels[level])
          if (peek(o.c_str())) op = o;
        if (op.empty()) return a;
        ++pos;
        const long long b = binary(level + 1);
        if ((op == "/" || op == "%") && b == 0) fail("division by zero");
        a = op == "||" ? (a || b) : op == "&&" ? (a && b) : op == "|" ? (a | b) : op == "^" ? (a ^ b)
          : op == "&" ? (a & b) : op == "==" ? (a == b) : op == "!=" ? (a != b) : op == "<" ? (a < b)
          : op == ">" ? (a > b) : op == "<=" ? (a <= b) : op == ">=" ? (a >= b) : op == "<<" ? (a << b)
          : op == ">>" ? (a >> b) : op == "+" ? a + b : op == "-" ? a - b : op == "*" ? a * b
          : op == "/" ? a / b : a % b;
      }
    };
    std::function<long long()> conditional = [&]() -> long long {
      const long long c = binary(0);
      if (!peek("?")) return c;
      ++pos;
      const long long a = conditional();
      if (!peek(":")) fail("'?' without ':'");
      ++pos;
      const long long b = conditional();
      return c ? a : b;
    };
    const long long v = conditional();
    if (pos != t.size()) fail("unexpected '" + t[pos] + "' in a constant expression");
    return v;
  }

 private:
  std::map<std::string, Macro> macros_;
};

struct Type {
  long size = 0, align = 1;
};

// The typedefs and struct layouts of the preprocessed tokens.
class Declarations {
 public:
  explicit Declarations(const Abi& abi) : abi_(abi) {}

  void read(const Tokens& t) {
    Tokens st;
    int depth = 0;
    for (const std::string& s : t) {
      st.push_back(s);
      if (s == "{") ++depth;
      if (s == "}") --depth;
      const bool function_body = s == "}" && depth == 0 && st[0] != "typedef" && st[0] != "struct";
      if ((s == ";" && depth == 0) || function_body) {
        statement(st);
        st.clear();
      }
    }
  }

  const StructLayout& layout(const std::string& name) const {
    auto it = layouts_.find(name);
    if (it == layouts_.end()) fail("no struct typedef " + name);
    return it->second;
  }

 private:
  void statement(const Tokens& t) {
    if (t.empty() || (t[0] != "typedef" && t[0] != "struct")) return;
    const bool td = t[0] == "typedef";
    size_t i = td ? 1 : 0;
    Type ty;
    if (t[i] == "struct" && (t[i + 1] == "{" || t.at(i + 2) == "{")) {
      const std::string tag = t[i + 1] == "{" ? "" : t[i + 1];
      size_t open = i + (tag.empty() ? 1 : 2), close = matching(t, open);
      StructLayout sl = members(Tokens(t.begin() + open + 1, t.begin() + close));
      ty = {sl.bytes, align_of_struct_};
      if (!tag.empty()) {
        types_["struct " + tag] = ty;
        layouts_["struct " + tag] = sl;  // for a typedef of the tag after it
      }
      i = close + 1;
      if (td)
        for (const std::string& n : names(t, i)) {
          types_[n] = ty;
          layouts_[n] = sl;
        }
      return;
    }
    if (!td) return;
    if (t[i] == "enum") {
      size_t e = i + 1;
      if (t[e] != "{") ++e;
      if (t[e] == "{") e = matching(t, e) + 1;
      for (const std::string& n : names(t, e)) types_[n] = {4, 4};
      return;
    }
    size_t e = i;
    Type base = specifier(t, e);
    const auto tagged = t[i] == "struct" ? layouts_.find("struct " + t.at(i + 1)) : layouts_.end();
    for (const std::string& n : names(t, e)) {
      types_[n] = base;
      if (tagged != layouts_.end()) layouts_[n] = tagged->second;  // typedef struct tag name
    }
  }

  static size_t matching(const Tokens& t, size_t open) {
    int depth = 0;
    for (size_t k = open; k < t.size(); ++k) {
      if (t[k] == "{" || t[k] == "(" || t[k] == "[") ++depth;
      if ((t[k] == "}" || t[k] == ")" || t[k] == "]") && --depth == 0) return k;
    }
    fail("unbalanced braces");
  }

  // The plain names of the declarators from i on (a typedef's; no arrays there).
  static std::vector<std::string> names(const Tokens& t, size_t i) {
    std::vector<std::string> n;
    for (; i < t.size(); ++i)
      if (ident_start(t[i][0])) n.push_back(t[i]);
    return n;
  }

  // The type that the specifiers from i on name; i moves past them.
  Type specifier(const Tokens& t, size_t& i) const {
    int longs = 0;
    std::string basic;
    bool any = false;
    for (; i < t.size(); ++i) {
      const std::string& s = t[i];
      if (s == "const" || s == "volatile" || s == "static" || s == "extern") continue;
      if (s == "unsigned" || s == "signed") {
        any = true;
        if (basic.empty()) basic = "int";
        continue;
      }
      if (s == "long") {
        ++longs, any = true;
        continue;
      }
      if (s == "char" || s == "short" || s == "int" || s == "float" || s == "double") {
        basic = s, any = true;
        continue;
      }
      if (!any && (s == "struct" || s == "enum")) {
        const std::string key = s + " " + t.at(i + 1);
        i += 2;
        if (s == "enum") return {4, 4};
        auto it = types_.find(key);
        if (it == types_.end()) fail("incomplete type " + key);
        return it->second;
      }
      if (!any && types_.count(s)) {
        ++i;
        return types_.at(s);
      }
      break;
    }
    if (!any) fail("unknown type at '" + (i < t.size() ? t[i] : std::string()) + "'");
    if (basic == "char") return {1, 1};
    if (basic == "short") return {2, 2};
    if (basic == "float") return {4, 4};
    if (basic == "double") {
      if (longs) fail("long double");
      return {8, 8};
    }
    const long w = longs == 0 ? 4 : longs == 1 ? abi_.pointer_bytes : 8;
    return {w, w};
  }

  // The members between a struct's braces, laid out.
  StructLayout members(const Tokens& t) {
    StructLayout sl;
    long offset = 0, align = 1;
    size_t i = 0;
    while (i < t.size()) {
      size_t end = i;
      for (int depth = 0; end < t.size() && !(t[end] == ";" && depth == 0); ++end)
        depth += t[end] == "{" || t[end] == "(" || t[end] == "[" ? 1 : t[end] == "}" || t[end] == ")" || t[end] == "]" ? -1 : 0;
      size_t k = i;
      const Type base = specifier(t, k);
      // declarators: pointers, a name (in parentheses for a function pointer), dimensions
      while (k < end) {
        bool pointer = false;
        std::string name;
        long count = 1;
        for (; k < end && t[k] != ","; ++k) {
          if (t[k] == "*") {
            pointer = true;
          } else if (t[k] == "[") {
            const size_t c = matching(t, k);
            count *= static_cast<long>(constant(Tokens(t.begin() + k + 1, t.begin() + c)));
            k = c;
          } else if (t[k] == "(") {
            const size_t c = matching(t, k);
            for (size_t q = k + 1; q < c; ++q)
              if (name.empty() && ident_start(t[q][0])) name = t[q];
            pointer = true;  // (*f)(...): a function pointer; its parameter list follows
            k = c;
          } else if (ident_start(t[k][0])) {
            name = t[k];
          }
        }
        const Type e = pointer ? Type{abi_.pointer_bytes, abi_.pointer_bytes} : base;
        if (count < 1) fail("array " + name + " of size " + std::to_string(count));
        offset = (offset + e.align - 1) / e.align * e.align;
        offset += e.size * count;
        align = std::max(align, e.align);
        sl.members.push_back({name, e.size * count});
        if (k < end) ++k;  // the comma
      }
      i = end + 1;
    }
    sl.bytes = (offset + align - 1) / align * align;
    align_of_struct_ = align;
    return sl;
  }

  long long constant(const Tokens& t) const {
    std::function<long long(const Tokens&)> size_of = [this](const Tokens& type) -> long long {
      size_t i = 0;
      Type ty = specifier(type, i);
      for (; i < type.size(); ++i)
        if (type[i] == "*") ty = {abi_.pointer_bytes, abi_.pointer_bytes};
      return ty.size;
    };
    return Preprocessor::evaluate(t, &size_of);
  }

  Abi abi_;
  long align_of_struct_ = 1;
  std::map<std::string, Type> types_;
  std::map<std::string, StructLayout> layouts_;
};

}  // namespace

StructLayout struct_layout(std::string_view text, const std::string& type_name, const Abi& abi,
                           const std::vector<std::string>& defines) {
  Preprocessor pp(defines);
  Declarations d(abi);
  d.read(pp.run(text));
  return d.layout(type_name);
}

}  // namespace rtigen::emit
